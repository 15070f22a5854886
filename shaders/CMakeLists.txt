# GLSL -> SPIR-V at build time, emitted as C headers (glslangValidator --vn) that the engine
# compiles in, so binaries carry their shaders. glslangValidator also writes a depfile, so
# editing an included file (shared/layout.h, *.glsl) rebuilds the shaders that include it.
set(GT_SHADER_SOURCES trace.comp baseline.comp)
set(GT_SPIRV_DIR ${CMAKE_BINARY_DIR}/shaders)
set(spv_headers)
foreach(src ${GT_SHADER_SOURCES})
  string(REPLACE "." "_" var ${src})
  set(out ${GT_SPIRV_DIR}/${src}.spv.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GT_SPIRV_DIR}
    COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.1 -I${CMAKE_CURRENT_SOURCE_DIR}
            --depfile ${out}.d --vn gt_spv_${var} -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
    DEPFILE ${out}.d
    COMMENT "glslang ${src}"
    VERBATIM)
  list(APPEND spv_headers ${out})
endforeach()
add_custom_target(gt_shaders ALL DEPENDS ${spv_headers})
set(GT_SPIRV_DIR ${GT_SPIRV_DIR} PARENT_SCOPE)
