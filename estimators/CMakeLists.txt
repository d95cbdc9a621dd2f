# estimators/: success and duration estimates by the back-off chain, composition over
# plans, calibration metrics and fits.
add_library(selfassess_estimators
  success_estimate.cc
  success_estimate.h
  success_estimator.cc
  success_estimator.h
)
add_library(selfassess::estimators ALIAS selfassess_estimators)
target_link_libraries(selfassess_estimators
  PUBLIC selfassess::model
  PRIVATE Boost::headers
)
