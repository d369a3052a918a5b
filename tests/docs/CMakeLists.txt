# The docs check: no absolute machine paths in Markdown, INI and CMake files, no text dated by
# work period (the rules: docs_rules.h). Reads the source tree only.
strata_add_test(test_docs
  SOURCES docs_rules.cpp source_files.cpp test_docs_rules.cpp test_docs_tree.cpp
  LIBRARIES strata::framework
  LABELS unit)
# `ctest -L docs` runs it alone. A directory label: gtest_discover_tests flattens a second label
# given in PROPERTIES into a property name.
set_property(DIRECTORY PROPERTY LABELS docs)
