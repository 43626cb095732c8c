# Runs the main job with --quick and checks what it promises: every CSV the
# figures are drawn from, report.md with its sections, and the key verdicts
# (Table 1 beside the identified model, Table 2's gains unstable once
# sampled, tuned gains that are stable). First its misuse: a bad option or
# an unusable --out is exit code 2 with one line, before any work; then a
# rerun over an earlier report replaces it whole.

# Misuse: each of these must exit 2 at once with one line on stderr.
get_filename_component(parent ${OUT} DIRECTORY)
set(file_out ${parent}/main_job_not_a_folder)
file(WRITE ${file_out} "a file\n")
set(case_rate_nan --rate nan --out ${OUT}_misuse)
set(case_rate_inf --rate inf --out ${OUT}_misuse)
set(case_rate_low --rate 10 --out ${OUT}_misuse)
set(case_reference --reference sine --out ${OUT}_misuse)
set(case_unknown --frobnicate --out ${OUT}_misuse)
set(case_stray stray --out ${OUT}_misuse)
set(case_out_file --quick --out ${file_out})
foreach(case rate_nan rate_inf rate_low reference unknown stray out_file)
  execute_process(COMMAND ${EXE} ${case_${case}} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 60)
  string(STRIP "${err}" err)
  string(FIND "${err}" "\n" newline)
  if(NOT rc EQUAL 2 OR err STREQUAL "" OR NOT newline EQUAL -1)
    message(FATAL_ERROR "misuse '${case}' (${case_${case}}): expected exit code 2 and one line, got ${rc}: '${err}'")
  endif()
  message("misuse '${case}': exit 2, '${err}'")
endforeach()
if(EXISTS ${OUT}_misuse)
  message(FATAL_ERROR "a rejected command line created its --out folder")
endif()
file(READ ${file_out} still)
if(NOT still STREQUAL "a file\n")
  message(FATAL_ERROR "--out naming a file changed the file")
endif()
file(REMOVE ${file_out})

# An earlier report with a file the new run does not write: it must go.
file(REMOVE_RECURSE ${OUT})
file(WRITE ${OUT}/.sloop-report "earlier report\n")
file(WRITE ${OUT}/report.md "# an earlier report\n")
file(WRITE ${OUT}/stale_from_an_earlier_run.csv "x\n1\n")
execute_process(COMMAND ${EXE} --quick --out ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
message("${log}")
if(rc)
  message(FATAL_ERROR "the main job failed (${rc}): ${err}")
endif()
if(EXISTS ${OUT}/stale_from_an_earlier_run.csv)
  message(FATAL_ERROR "the rerun kept a file of the earlier report: it must replace the folder whole")
endif()
get_filename_component(out_name ${OUT} NAME)
file(GLOB leftovers LIST_DIRECTORIES true ${parent}/.${out_name}.*)
if(leftovers)
  message(FATAL_ERROR "temporary folders left beside --out: ${leftovers}")
endif()
foreach(f report.md experiment.csv stability_continuous.csv stability_100khz.csv stability_1mhz.csv
          step_responses.csv step_errors_continuous.csv step_errors_sampled.csv bode_continuous.csv bode_100khz.csv
          bode_1mhz.csv nyquist_continuous.csv nyquist_100khz.csv nyquist_1mhz.csv ms_tradeoff.csv pwm_controlled.csv pwm_uncontrolled.csv duty_pwm_controlled.csv
          duty_pwm_uncontrolled.csv compensation.csv)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "the main job did not write ${f}")
  endif()
endforeach()
file(READ ${OUT}/report.md report)
foreach(needle "## 1. Experiment and 2. identification" "## 3. Stability" "## 4. Tuning" "## 5. Tracking"
               "## 6. Hysteresis compensation" "## 7. Margins, sensitivity and step metrics" "| Table 1 (paper) | -344.3 |" "verdict: stable"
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
# Every figure report.md links is in the folder (one that was not drawn is
# named as such, never linked).
string(REGEX MATCHALL "!\\[[^]]*\\]\\(([^)]+)\\)" links "${report}")
foreach(link IN LISTS links)
  string(REGEX REPLACE "^.*\\(([^)]+)\\)$" "\\1" fig "${link}")
  if(NOT EXISTS ${OUT}/${fig})
    message(FATAL_ERROR "report.md links ${fig}, which is not in ${OUT}")
  endif()
endforeach()
message("main job report checked: ${OUT}/report.md")
