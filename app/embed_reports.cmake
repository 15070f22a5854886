# cmake -DOUT=header -DIN="a.json;b.json" -P embed_reports.cmake: a header holding each IN file's
# text in `static const char* const kEmbeddedReports[]` (raw string literals; no file may
# contain )gt_embed"), followed by a null pointer.
set(body "// Generated from the committed accuracy reports; do not edit.\nstatic const char* const kEmbeddedReports[] = {\n")
foreach(f IN LISTS IN)
  file(READ ${f} text)
  string(APPEND body "R\"gt_embed(${text})gt_embed\",\n")
endforeach()
string(APPEND body "nullptr};\n")
file(WRITE ${OUT} "${body}")
