# plans/: whole plans — the plan IR and its builder, the exact engine and its
# polynomials, the Monte Carlo program and sampler, random numbers, and the plan
# assessor (a priori, what-if, in situ, explanations, comparisons).
selfassess_module(plans
  SOURCES
    assessment.cc
    assessment.h
    in_situ.cc
    in_situ.h
    monte_carlo_summary.cc
    monte_carlo_summary.h
    plan.cc
    plan.h
    plan_assessor.cc
    plan_assessor.h
    plan_builder.cc
    plan_builder.h
    plan_comparison.cc
    plan_comparison.h
    plan_composition.cc
    plan_composition.h
    plan_duration.cc
    plan_duration.h
    plan_exact.cc
    plan_exact.h
    plan_explanation.cc
    plan_explanation.h
    plan_monte_carlo.cc
    plan_monte_carlo.h
    plan_program.cc
    plan_program.h
    polynomial_moments.cc
    positive_polynomial.cc
    positive_polynomial.h
    random.cc
    random.h
    root_conditions.cc
    root_conditions.h
    small_pod_vector.h
  PRIVATE_LIBS Boost::headers fmt::fmt
)
# The Monte Carlo sampler's hot loop: std::sqrt without the errno branch (a libm call
# on a negative argument, which would spill every live floating-point value around it).
set_source_files_properties(plan_monte_carlo.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
