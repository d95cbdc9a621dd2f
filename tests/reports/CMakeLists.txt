selfassess_test(reports_test SOURCES mission_report_test.cc report_format_test.cc LIBS selfassess::reports)
