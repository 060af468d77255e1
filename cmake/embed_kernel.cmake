# Script mode: writes OUT, a C++ file defining kKernel_NAME as the text of IN
# with each `#include "shared/X.h"` line replaced by kernels/shared/X.h between
# #line markers (so build logs point at the real file and line).
file(READ ${IN} text)
string(REGEX MATCHALL "#include \"shared/[A-Za-z0-9_]+\\.h\"" includes "${text}")
list(REMOVE_DUPLICATES includes)
foreach(inc IN LISTS includes)
  string(REGEX REPLACE "#include \"(shared/[A-Za-z0-9_]+\\.h)\"" "\\1" rel "${inc}")
  file(READ ${SHARED_DIR}/${rel} htext)
  string(FIND "${text}" "${inc}" pos)
  string(SUBSTRING "${text}" 0 ${pos} prefix)
  string(REGEX MATCHALL "\n" newlines "${prefix}")
  list(LENGTH newlines line_of_include)
  math(EXPR next "${line_of_include} + 2")
  string(REPLACE "${inc}" "#line 1 \"${SHARED_DIR}/${rel}\"\n${htext}\n#line ${next} \"${IN}\"" text "${text}")
endforeach()
file(WRITE ${OUT} "// Generated from ${IN} by cmake/embed_kernel.cmake.\nnamespace clvr {\nextern const char* const kKernel_${NAME};\nconst char* const kKernel_${NAME} = R\"CLVR_KERNEL(#line 1 \"${IN}\"\n${text})CLVR_KERNEL\";\n}  // namespace clvr\n")
