strata_add_test(test_evaluation SOURCES test_evaluation.cpp
                LIBRARIES strata::framework LABELS unit SDK)
