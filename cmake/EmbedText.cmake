# Script mode: writes OUTPUT, a C++ file defining motobalance::data::SYMBOL() with INPUT's text.
file(READ ${INPUT} content)
string(LENGTH "${content}" len)
set(chunks "")
set(pos 0)
# Split into chunks so no single string literal exceeds compiler limits.
while(pos LESS len)
  string(SUBSTRING "${content}" ${pos} 4000 piece)
  string(APPEND chunks "R\"mbdata(${piece})mbdata\"\n")
  math(EXPR pos "${pos} + 4000")
endwhile()
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#include <string_view>\nnamespace motobalance::data {\nstd::string_view ${SYMBOL}() {\n  static constexpr char kText[] =\n${chunks};\n  return {kText, sizeof(kText) - 1};\n}\n}  // namespace motobalance::data\n")
