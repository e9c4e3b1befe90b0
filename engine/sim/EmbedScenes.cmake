# Writes OUT (a .cpp) holding every scene JSON in SCENES (a ;-list) as a string literal.
# Run at build time: cmake -DOUT=... -DSCENES=... -P EmbedScenes.cmake
set(body "// Generated from resources/scenes by EmbedScenes.cmake; do not edit.\n")
string(APPEND body "#include \"sim/EmbeddedScenes.hpp\"\n\nnamespace traverse::sim::detail {\n\n")
string(APPEND body "const std::vector<EmbeddedScene>& embeddedScenes() {\n")
string(APPEND body "  static const std::vector<EmbeddedScene> scenes = {\n")
foreach(file ${SCENES})
  get_filename_component(name ${file} NAME_WE)
  file(READ ${file} text)
  string(APPEND body "    {\"${name}\", R\"traverse_json(${text})traverse_json\"},\n")
endforeach()
string(APPEND body "  };\n  return scenes;\n}\n\n}  // namespace traverse::sim::detail\n")
file(WRITE ${OUT}.tmp "${body}")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.tmp ${OUT})
