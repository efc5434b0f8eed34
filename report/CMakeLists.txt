# report: run directory -> self-contained HTML. Filled by the report work (issue 5).
add_library(upanel_report INTERFACE)
add_library(upanel::report ALIAS upanel_report)
