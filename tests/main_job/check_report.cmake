# Runs the main job with --quick and checks what it promises: every CSV the
# figures are drawn from, report.md with its sections, and the key verdicts
# (Table 1 beside the identified model, Table 2's gains unstable once
# sampled, tuned gains that are stable).
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} --quick --out ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
message("${log}")
if(rc)
  message(FATAL_ERROR "the main job failed (${rc}): ${err}")
endif()
foreach(f report.md experiment.csv stability_continuous.csv stability_100khz.csv stability_1mhz.csv
          step_responses.csv pwm_controlled.csv pwm_uncontrolled.csv duty_pwm_controlled.csv
          duty_pwm_uncontrolled.csv compensation.csv)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "the main job did not write ${f}")
  endif()
endforeach()
file(READ ${OUT}/report.md report)
foreach(needle "## 1. Experiment and 2. identification" "## 3. Stability" "## 4. Tuning" "## 5. Tracking"
               "## 6. Hysteresis compensation" "| Table 1 (paper) | -344.3 |" "verdict: stable"
               "Neither of Table 2's gain sets survives sampling")
  string(FIND "${report}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "report.md lacks '${needle}'")
  endif()
endforeach()
# The identified slow pole lies within 10 % of Table 1's -344.3 rad/s.
string(REGEX MATCH "\\| identified by sloop \\| (-[0-9.]+) \\|" m "${report}")
if(NOT m)
  message(FATAL_ERROR "report.md has no identified model row")
endif()
set(ok 0)
if(CMAKE_MATCH_1 LESS -310 AND CMAKE_MATCH_1 GREATER -380)
  set(ok 1)
endif()
if(NOT ok)
  message(FATAL_ERROR "identified slow pole ${CMAKE_MATCH_1} rad/s is not within 10 % of -344.3")
endif()
# Scenario B's tuned loops are stable: small-signal spectral radius below 1.
string(REGEX MATCHALL "\\| sloop [^|]+ \\| [^|]+ \\| [^|]+ \\| [^|]+ \\| [^|]+ \\| [^|]+ \\| (0\\.[0-9]+) \\|" rows "${report}")
list(LENGTH rows n)
if(n LESS 2)
  message(FATAL_ERROR "report.md lacks two stable tuned rows in scenario B (found ${n})")
endif()
message("main job report checked: ${OUT}/report.md")
