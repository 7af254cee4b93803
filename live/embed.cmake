# Writes OUTPUT: a C++ source defining iceload::live::bridge_html(), the text of INPUT.
file(READ ${INPUT} text)
string(LENGTH "${text}" length)
# a raw string literal, split so that no piece exceeds the compilers' literal limits
set(pieces "")
set(offset 0)
while(offset LESS length)
  string(SUBSTRING "${text}" ${offset} 8000 piece)
  string(APPEND pieces "  R\"iceload_html(${piece})iceload_html\"\n")
  math(EXPR offset "${offset} + 8000")
endwhile()
file(WRITE ${OUTPUT} "// Generated from live/web/bridge.html by live/embed.cmake; do not edit.\n"
  "#include <string_view>\n"
  "namespace iceload::live {\n"
  "std::string_view bridge_html() {\n"
  "  static constexpr char text[] =\n${pieces};\n"
  "  return {text, sizeof(text) - 1};\n"
  "}\n"
  "}  // namespace iceload::live\n")
