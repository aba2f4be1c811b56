# Tests of include/nlhinf/design (the gain design of Sec. VII.D, NLopt) and of `nlhinf design`
# with design = "min_energy" / "max_convergence". Each test is named after what it proves; the
# references they compare with share no code with nlhinf::design (design_fixtures.hpp).

nlhinf_add_catch_test(design_unit
  SOURCES symmetric.test.cpp certificate_structure.test.cpp certify.test.cpp problem.test.cpp
          min_energy.test.cpp max_convergence.test.cpp bandwidth_limit.test.cpp channel_crossovers.test.cpp
          riccati.test.cpp hinf_norm.test.cpp
          within_limits.test.cpp
  LIBRARIES nlhinf::design)

# ---- the command line ----------------------------------------------------------------------------
if(TARGET nlhinf_app)
  set(_scenarios "${PROJECT_SOURCE_DIR}/data/scenarios")
  set(_run_cli "${PROJECT_SOURCE_DIR}/tests/cli/run_cli.cmake")

  # nlhinf_design_cli_test(<name> ARGS ... [EXIT n] [STDOUT re...] [STDERR re...] [FILES f...]
  #                        [NO_FILES] [CSV col=re...] [CSV_ROWS n] [CSV_FILE f] [RERUN args...]
  #                        [COMPARE stdout|file]) — the case format of tests/cli/run_cli.cmake.
  function(nlhinf_design_cli_test name)
    cmake_parse_arguments(T "NO_FILES" "EXIT;CSV_ROWS;CSV_FILE;COMPARE"
                          "ARGS;STDOUT;STDERR;STDOUT_NOT;STDERR_NOT;FILES;CSV;RERUN" ${ARGN})
    if(NOT DEFINED T_EXIT)
      set(T_EXIT 0)
    endif()
    string(MD5 hash "${name}")
    string(SUBSTRING "${hash}" 0 12 id)
    set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${id}")
    set(content "set(NLHINF [==[$<TARGET_FILE:nlhinf_app>]==])\nset(WORK [==[${work}]==])\nset(EXIT ${T_EXIT})\n")
    foreach(var ARGS STDOUT STDERR STDOUT_NOT STDERR_NOT FILES CSV RERUN)
      if(DEFINED T_${var})
        string(APPEND content "set(${var} \"\")\n")
        foreach(item IN LISTS T_${var})
          string(APPEND content "list(APPEND ${var} [==[${item}]==])\n")
        endforeach()
      endif()
    endforeach()
    if(T_NO_FILES OR DEFINED T_FILES)
      string(APPEND content "set(FILES_CHECK ON)\n")
    endif()
    foreach(var CSV_ROWS CSV_FILE COMPARE)
      if(DEFINED T_${var})
        string(APPEND content "set(${var} [==[${T_${var}}]==])\n")
      endif()
    endforeach()
    set(case_file "${CMAKE_CURRENT_BINARY_DIR}/cases/${id}.cmake")
    file(GENERATE OUTPUT "${case_file}" CONTENT "${content}")
    add_test(NAME "design cli: ${name}" COMMAND ${CMAKE_COMMAND} -DCASE=${case_file} -P ${_run_cli})
  endfunction()

  foreach(scenario f16_min_energy f16_min_energy_feasible f16_max_convergence f16_max_convergence_feasible
                   lynx_hover_min_energy lynx_hover_max_convergence)
    nlhinf_design_cli_test("check accepts the shipped scenario ${scenario}.toml"
      ARGS check ${_scenarios}/${scenario}.toml STDOUT "^ok\n$" STDERR "^$")
  endforeach()

  nlhinf_design_cli_test("min_energy at the paper's beta = -11.78 (F-16 mode 1, literal Eq. 28): feasible, J = 9.0032 at (6.2959, 6.4358), lambda_max_bar = beta"
    ARGS design ${_scenarios}/f16_min_energy.toml STDERR "^$" CSV_ROWS 1
    CSV "mode=^velocity_body_rate$" "design=^min_energy$" "c_sigma_bar=^6\\.2958" "c_omega_bar=^6\\.4357"
        "c_omega_eps_bar=^$" "c_sigma=^2012" "c_omega=^2039" "bound_c_sigma_bar=^0\\.81649658"
        "bound_c_omega_bar=^1\\.578" "lambda_max_bar=^-11\\.7(8|79999999)" "lambda_max=^-151824[0-9]+\\.[0-9]+$"
        "J=^9\\.0031" "feasible=^1$")
  nlhinf_design_cli_test("max_convergence at the paper's J = 0.0454 (F-16 mode 1, literal Eq. 28): exit 4, the best point printed (lambda_max_bar = 0.25 as C_sigma_bar -> 0, feasible 0)"
    ARGS design ${_scenarios}/f16_max_convergence.toml EXIT 4 CSV_ROWS 1
    CSV "design=^max_convergence$" "c_sigma_bar=^4\\.54" "c_omega_bar=^0\\.045399999" "lambda_max_bar=^0\\.25000000000"
        "J=^0\\.0454" "feasible=^0$"
    STDERR "f16_max_convergence.toml:[0-9]+:[0-9]+: controller.energy: no gains with J = 0.0454 make the certificate negative definite"
           "the least lambda_max_bar on J = 0.0454 is 0.25, at c_sigma_bar = 4.54e-08, c_omega_bar = 0.0454 \\(an infimum, approached as c_sigma_bar -> 0\\)"
           "lambda_max_bar < 0 needs J > 2.30"
           "the row printed is that best point \\(feasible = 0\\)")
  nlhinf_design_cli_test("max_convergence exit 4 with -o still writes the best point to the file (and nothing else)"
    ARGS design ${_scenarios}/f16_max_convergence.toml -o @WORK@/best.csv EXIT 4 STDOUT "^$"
    STDERR "controller.energy: no gains with J = 0.0454" FILES best.csv CSV_FILE best.csv
    CSV "c_omega_bar=^0\\.045399999" "feasible=^0$")
  nlhinf_design_cli_test("min_energy feasible variant (beta = lambda_max_bar of the bounds solution, F-16 mode 1): J below the bounds solution's 3.7503"
    ARGS design ${_scenarios}/f16_min_energy_feasible.toml STDERR "^$"
    CSV "design=^min_energy$" "J=^2\\.3207" "lambda_max_bar=^-0\\.00963" "feasible=^1$")
  nlhinf_design_cli_test("max_convergence feasible variant (J = 3.7503 of the bounds solution, F-16 mode 1): lambda_max_bar below the bounds solution's -0.00963"
    ARGS design ${_scenarios}/f16_max_convergence_feasible.toml STDERR "^$"
    CSV "design=^max_convergence$" "J=^3\\.7502935" "lambda_max_bar=^-1\\.1028" "feasible=^1$")
  nlhinf_design_cli_test("min_energy, Lynx hover: both loops, c_omega_eps from A22 alone, feasible"
    ARGS design ${_scenarios}/lynx_hover_min_energy.toml STDERR "^$"
    CSV "mode=^hover$" "design=^min_energy$" "c_sigma_bar=^[0-9]" "c_omega_bar=^[0-9]" "c_omega_eps_bar=^[0-9]"
        "c_eta_bar=^[0-9]" "c_eta=^[0-9]" "feasible=^1$")
  nlhinf_design_cli_test("max_convergence, Lynx hover: feasible at the bounds solution's J"
    ARGS design ${_scenarios}/lynx_hover_max_convergence.toml STDERR "^$"
    CSV "mode=^hover$" "design=^max_convergence$" "J=^6\\.0703897" "lambda_max_bar=^-" "feasible=^1$")
  nlhinf_design_cli_test("min_energy, F-16 velocity_attitude through --set: c_omega_eps_bar = 3.9782 from A22 alone, lambda_max_bar = beta = -1, feasible"
    ARGS design ${_scenarios}/f16_velocity_attitude.toml --set "controller.design=\"min_energy\"" --set controller.beta=-1
    STDERR "^$" CSV "mode=^velocity_attitude$" "c_omega_eps_bar=^3\\.97820" "lambda_max_bar=^-1" "feasible=^1$")
  nlhinf_design_cli_test("max_convergence, Lynx hover velocity loop only: C_sigma_bar = J, lambda_max_bar = 1/4 - 3/8 J^2"
    ARGS design ${_scenarios}/lynx_hover_velocity_only.toml --set "controller.design=\"max_convergence\"" --set controller.energy=2
    STDERR "^$" CSV "c_sigma_bar=^2$" "lambda_max_bar=^-1\\.25$" "J=^2$" "feasible=^1$")

  foreach(scenario f16_min_energy f16_max_convergence_feasible lynx_hover_min_energy)
    nlhinf_design_cli_test("design ${scenario}.toml is deterministic: two runs print identical bytes"
      ARGS design ${_scenarios}/${scenario}.toml RERUN design ${_scenarios}/${scenario}.toml COMPARE stdout)
  endforeach()
  nlhinf_design_cli_test("design -o of an optimizing design writes the same bytes as stdout"
    ARGS design ${_scenarios}/f16_min_energy_feasible.toml -o @WORK@/out.csv STDOUT "^$" FILES out.csv
    RERUN design ${_scenarios}/f16_min_energy_feasible.toml COMPARE out.csv)

  nlhinf_design_cli_test("min_energy with beta >= 0 is an invalid scenario (exit 3) naming controller.beta, and writes nothing"
    ARGS design ${_scenarios}/f16_min_energy.toml --set controller.beta=0 -o @WORK@/out.csv EXIT 3 STDOUT "^$"
    STDERR "^error: --set controller.beta: expected a number < 0" NO_FILES)
  nlhinf_design_cli_test("min_energy with beta below every reachable lambda_max (gains <= 1e8): exit 4 with the lowest lambda_max found"
    ARGS design ${_scenarios}/f16_min_energy.toml --set controller.beta=-1e40 EXIT 4 CSV "feasible=^0$"
    STDERR "--set controller.beta: no normalized gains up to 1e\\+08 reach lambda_max_bar <= beta = -1e\\+40"
           "the lowest lambda_max_bar found is -[0-9.e+]+ at c_sigma_bar = ")
  nlhinf_design_cli_test("max_convergence with gamma <= rho_u is an invalid scenario (exit 3), and writes nothing"
    ARGS design ${_scenarios}/f16_max_convergence.toml --set controller.rho_u=2 -o @WORK@/out.csv EXIT 3 STDOUT "^$"
    STDERR "gamma must exceed rho_u" NO_FILES)
  nlhinf_design_cli_test("max_convergence with energy <= 0 is an invalid scenario (exit 3)"
    ARGS design ${_scenarios}/f16_max_convergence.toml --set controller.energy=0 EXIT 3 STDOUT "^$"
    STDERR "controller.energy")
  # ---- the price of the certificate and designs under implementation limits -----------------------
  set(_f16 "${_scenarios}/f16_gust_L1750.toml")
  nlhinf_design_cli_test("design reports the price of the certificate, F-16 mode 1: its own delay margin 1.29 ms, at most 3.52 ms for any certified design, 223 Hz"
    ARGS design ${_f16} STDERR "^$"
    CSV "delay_margin_s=^0\\.00129069" "crossover_rad_s=^1217\\.2" "limits_met=^$" "max_certified_delay_margin_s=^0\\.003521"
        "min_certified_crossover_rad_s=^446\\.1" "min_certified_sample_rate_hz=^223\\.1" "min_certified_c_omega_bar=^1\\.33458"
        "min_certified_c_omega=^42298" "weight_scale=^$" "certified_problem=^normalized$")
  nlhinf_design_cli_test("bounds in the physical problem: another certificate, another price (35 ms, 22.4 Hz for the F-16 in feet)"
    ARGS design ${_f16} --set "controller.gains=\"physical\"" STDERR "^$"
    CSV "certified_problem=^physical$" "feasible=^1$" "max_certified_delay_margin_s=^0\\.0350" "min_certified_sample_rate_hz=^22\\.4")
  nlhinf_design_cli_test("design of the hover: no floor under the certified bandwidth (inf, 0 Hz)"
    ARGS design ${_scenarios}/lynx_hover.toml STDERR "^$"
    CSV "max_certified_delay_margin_s=^inf$" "min_certified_sample_rate_hz=^0$" "min_certified_c_omega_bar=^0$")
  nlhinf_design_cli_test("check warns that 100 Hz cannot hold any certified F-16 mode-1 design, naming the 223 Hz it needs"
    ARGS check ${_f16} --set controller.sample_rate=100 STDOUT "^ok\n$"
    STDERR "^warning: --set controller.sample_rate: no design certified by M of Eq. \\(28\\) at gamma = 2, rho_u = 1 \\(normalized units\\) can be held at 100 Hz: it needs at least 223\\.14 Hz")
  nlhinf_design_cli_test("bounds at 100 Hz: exit 4 after the row, the delay margin and the hold named against the limit"
    ARGS design ${_f16} --set controller.sample_rate=100 EXIT 4 CSV "limits_met=^0$" "feasible=^1$"
    STDERR "warning: --set controller.sample_rate: no design certified"
           "error: --set controller.sample_rate: the design's smallest loop-at-a-time delay margin is 0\\.00129069 s \\(loop l\\), below the 0\\.005 s \\(half a sample at 100 Hz\\)"
           "has more than 0\\.00352141 s \\(max_certified_delay_margin_s\\)"
           "error: --set controller.sample_rate: a zero-order hold at 100 Hz does not hold the design's loop")
  nlhinf_design_cli_test("bounds with max_crossover: exit 4 naming controller.max_crossover and the least certified crossover"
    ARGS design ${_f16} --set controller.max_crossover=300 EXIT 4 CSV "limits_met=^0$"
    STDERR "error: --set controller.max_crossover: the design's crossover is 1217\\.2[0-9]* rad/s \\(loop l\\), above controller.max_crossover = 300 rad/s; every design certified at gamma = 2, rho_u = 1 \\(M of Eq. \\(28\\), normalized units\\) crosses over at 446\\.138 rad/s or more")
  nlhinf_design_cli_test("given gains under a limit they miss: a warning, not an error (the design is an analysis)"
    ARGS design ${_scenarios}/f16_velocity_body_rate.toml --set controller.min_delay_margin=0.5 CSV "limits_met=^0$"
    STDERR "warning: --set controller.min_delay_margin: the design's smallest loop-at-a-time delay margin is 0\\.16[0-9]+ s")
  nlhinf_design_cli_test("min_gamma, F-16 mode 1, 2 ms of delay margin: gamma = 1.3795, the margin met at 2 ms, certified"
    ARGS design ${_f16} --set "controller.design=\"min_gamma\"" --set controller.min_delay_margin=0.002 STDERR "^$"
    CSV "design=^min_gamma$" "gamma=^1\\.3794" "feasible=^1$" "limits_met=^1$" "delay_margin_s=^0\\.0020000" "lambda_max_bar=^-"
        "weight_scale=^1$" "max_certified_delay_margin_s=^0\\.00222")
  nlhinf_design_cli_test("max_performance, F-16 mode 1, 2 ms of delay margin: the weights scaled by 5.571, certified"
    ARGS design ${_f16} --set "controller.design=\"max_performance\"" --set controller.min_delay_margin=0.002 STDERR "^$"
    CSV "design=^max_performance$" "gamma=^2$" "rho_sigma=^5\\.5709" "rho_omega=^5\\.5709" "rho_eta=^5\\.5709"
        "weight_scale=^5\\.5709" "feasible=^1$" "limits_met=^1$")
  foreach(design min_gamma max_performance)
    nlhinf_design_cli_test("${design}, F-16 mode 1, 60 ms of delay margin: exit 4 with the certificate's price in the message"
      ARGS design ${_f16} --set "controller.design=\"${design}\"" --set controller.min_delay_margin=0.06 EXIT 4
      CSV "feasible=^0$" "limits_met=^1$"
      STDERR "error: --set controller.min_delay_margin: no (gains|weight scale)"
             "the certificate's price[a-z ]*: every certified design has a delay margin of at most 0\\.00[34][0-9]+ s"
             "the row printed is the best point found")
  endforeach()
  nlhinf_design_cli_test("max_performance, Lynx hover at 100 Hz with 60 ms of delay margin: certified, limits met"
    ARGS design ${_scenarios}/lynx_hover.toml --set "controller.design=\"max_performance\"" --set controller.min_delay_margin=0.06
         --set controller.sample_rate=100 STDERR "^$"
    CSV "feasible=^1$" "limits_met=^1$" "delay_margin_s=^0\\.065" "weight_scale=^[0-9.]+e-0[0-9]$"
    RERUN design ${_scenarios}/lynx_hover.toml --set "controller.design=\"max_performance\"" --set controller.min_delay_margin=0.06
          --set controller.sample_rate=100 COMPARE stdout)
  # The shipped designs within the price: valid, certified, within their limits, and they fly.
  foreach(scenario f16_largest_delay_margin f16_certified_400hz f16_velocity_attitude_largest_delay_margin
                   lynx_hover_100hz multirotor_hover_100hz)
    nlhinf_design_cli_test("check accepts the shipped scenario ${scenario}.toml, without a sample-rate warning"
      ARGS check ${_scenarios}/${scenario}.toml STDOUT "^ok\n$" STDERR "^$")
    nlhinf_design_cli_test("design of the shipped ${scenario}.toml: max_performance, certified, its limits met"
      ARGS design ${_scenarios}/${scenario}.toml STDERR "^$"
      CSV "design=^max_performance$" "feasible=^1$" "limits_met=^1$" "lambda_max_bar=^-" "weight_scale=^[0-9]")
    nlhinf_design_cli_test("run of the shipped ${scenario}.toml (0.5 s): the dissipation inequality holds"
      ARGS run ${_scenarios}/${scenario}.toml --set simulation.duration=0.5 -o @WORK@/run.csv
      STDERR "dissipation \\(normalized\\): int z'z = [^\n]*: margin 0\\.[0-9]" FILES run.csv)
  endforeach()
endif()
