# notebooks-free-reports/: the reports a user would otherwise build in a notebook —
# the mission report (Markdown and JSON) for now; calibration and model reports later.
# Uses data/ and plans/ (and what they use) only (DESIGN.md section 1).
selfassess_module(reports
  SOURCES
    mission_report.cc
    mission_report.h
    mission_report_json.cc
    mission_report_markdown.cc
    report_format.cc
    report_format.h
  PRIVATE_LIBS nlohmann_json::nlohmann_json fmt::fmt
)
