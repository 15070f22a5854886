# cmake -DIN=file -DOUT=header -P embed_text.cmake: a header holding IN's text as
# `static const char kEmbeddedText[]` (a raw string literal; IN must not contain )gt_embed").
file(READ ${IN} text)
file(WRITE ${OUT} "// Generated from ${IN}; do not edit.\nstatic const char kEmbeddedText[] = R\"gt_embed(${text})gt_embed\";\n")
