selfassess_test(plans_test
  SOURCES
    plan_builder_test.cc
    plan_composition_test.cc
    plan_exact_test.cc
    plan_monte_carlo_test.cc
    positive_polynomial_test.cc
    random_test.cc
    small_pod_vector_test.cc
  LIBS selfassess::plans
)
