# The docs the code, the config and the docs cite: every docs/<file>.md#<section> a tracked file
# names exists, and none of the outside documents the code used to cite comes back
# (check_citations.py says what it reads and what it refuses).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "no Python 3 interpreter: the docs' citation check is left out")
  return()
endif()
add_test(NAME Docs.CitedSectionsExist
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(Docs.CitedSectionsExist PROPERTIES TIMEOUT 120)
