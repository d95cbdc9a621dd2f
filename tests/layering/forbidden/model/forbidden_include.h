// A fixture of the layering test (tests/layering/CMakeLists.txt), never compiled: a
// model/ header that includes a header of goalmgr/, which model/ may not use.
#include "model/term.h"
#include "goalmgr/goal.h"
