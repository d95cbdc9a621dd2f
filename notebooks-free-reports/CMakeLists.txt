# notebooks-free-reports/: the reports a user would otherwise build in a notebook —
# the mission report (Markdown and JSON) for now; calibration and model reports later.
# Depends on model/, estimators/ and data/ only (DESIGN.md section 1).
add_library(selfassess_reports
  mission_report.cc
  mission_report.h
  mission_report_json.cc
  mission_report_markdown.cc
  report_format.cc
  report_format.h
)
add_library(selfassess::reports ALIAS selfassess_reports)
target_link_libraries(selfassess_reports
  PUBLIC selfassess::data selfassess::estimators selfassess::model
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt
)
