# Tests of the nlhinf command-line tool: Catch2 unit tests of its library (nlhinf_cli), and runs of
# the built binary through run_cli.cmake, each named after what it proves.

nlhinf_add_catch_test(cli_unit
  SOURCES format.test.cpp output.test.cpp scenario.test.cpp design.test.cpp run.test.cpp plant.test.cpp
  LIBRARIES nlhinf_cli)
target_compile_definitions(cli_unit PRIVATE
  NLHINF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NLHINF_CLI_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# Interrupted output: write_output under signals, exceptions and write errors (forked children),
# and a real `nlhinf run` stopped by SIGINT/SIGTERM while it computes and while it writes.
find_package(Threads REQUIRED)
nlhinf_add_catch_test(cli_interrupt
  SOURCES interrupt.test.cpp
  LIBRARIES nlhinf_cli Threads::Threads)
target_compile_definitions(cli_interrupt PRIVATE
  NLHINF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NLHINF_BINARY="$<TARGET_FILE:nlhinf_app>")
add_dependencies(cli_interrupt nlhinf_app)

set(_scenarios "${PROJECT_SOURCE_DIR}/data/scenarios")
set(_bad "${PROJECT_SOURCE_DIR}/tests/data/bad")
set(_cli_data "${CMAKE_CURRENT_SOURCE_DIR}/data")

# nlhinf_cli_test(<name> ARGS <arg>... [EXIT <code>] [STDOUT <re>...] [STDERR <re>...]
#                 [STDOUT_NOT <re>...] [STDERR_NOT <re>...] [FILES <file>...] [NO_FILES]
#                 [SEED <file>... [SEED_REPLACED]] [CSV <column=re>...] [CSV_ROWS <n>] [CSV_FILE <file>]
#                 [RERUN <arg>...] [COMPARE stdout|<file>])
# See run_cli.cmake. Each test runs in its own empty folder (@WORK@ in the arguments); with FILES
# or NO_FILES the folder must afterwards hold exactly those files (hidden ones included).
function(nlhinf_cli_test name)
  cmake_parse_arguments(T "NO_FILES;SEED_REPLACED" "EXIT;CSV_ROWS;CSV_FILE;COMPARE"
                        "ARGS;STDOUT;STDERR;STDOUT_NOT;STDERR_NOT;FILES;SEED;CSV;RERUN" ${ARGN})
  if(NOT DEFINED T_EXIT)
    set(T_EXIT 0)
  endif()
  string(MAKE_C_IDENTIFIER "${name}" id)
  string(MD5 hash "${name}")
  string(SUBSTRING "${hash}" 0 8 hash)
  string(SUBSTRING "${id}" 0 40 id)
  set(id "${id}_${hash}")
  set(work "${CMAKE_CURRENT_BINARY_DIR}/work/${id}")
  set(content "set(NLHINF [==[$<TARGET_FILE:nlhinf_app>]==])\nset(WORK [==[${work}]==])\nset(EXIT ${T_EXIT})\n")
  foreach(var ARGS STDOUT STDERR STDOUT_NOT STDERR_NOT FILES SEED CSV RERUN)
    if(DEFINED T_${var})
      string(APPEND content "set(${var} \"\")\n")
      foreach(item IN LISTS T_${var})
        string(APPEND content "list(APPEND ${var} [==[${item}]==])\n")
      endforeach()
    endif()
  endforeach()
  if(T_SEED_REPLACED)
    string(APPEND content "set(FILES_CHANGED \"${T_SEED}\")\n")
  endif()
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
  add_test(NAME "cli: ${name}"
           COMMAND ${CMAKE_COMMAND} -DCASE=${case_file} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
endfunction()

set(_design_header "mode,design,gamma,rho_sigma,rho_omega,rho_eta,rho_u,c_sigma_bar,c_omega_bar,c_omega_eps_bar,c_eta_bar,c_sigma,c_omega,c_omega_eps,c_eta,bound_c_sigma_bar,bound_c_omega_bar,bound_c_omega_eps_bar,lambda_max,lambda_max_bar,J,feasible,delay_margin_s,crossover_rad_s,limits_met,max_certified_delay_margin_s,min_certified_crossover_rad_s,min_certified_sample_rate_hz,min_certified_c_omega_bar,min_certified_c_omega,weight_scale,certified_problem")
set(_position ":[0-9]+:[0-9]+: ")

# ---- command line ----------------------------------------------------------------------------
nlhinf_cli_test("--version prints 'nlhinf ${PROJECT_VERSION}'"
  ARGS --version STDOUT "^nlhinf ${PROJECT_VERSION}\n$")
nlhinf_cli_test("--help exits 0 and lists the commands and exit codes"
  ARGS --help STDOUT "check" "design" "run" "linearize" "Exit codes: 0 ok, 2 command-line usage")
nlhinf_cli_test("no command is a usage error (exit 2)"
  ARGS EXIT 2 STDERR "^error: .*subcommand")
nlhinf_cli_test("an unknown option is a usage error (exit 2)"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml --frobnicate EXIT 2 STDERR "^error: " NO_FILES)
nlhinf_cli_test("--set without '=' is a usage error (exit 2)"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml --set controller.gamma -o @WORK@/out.csv
  EXIT 2 STDERR "--set expects KEY=VALUE" NO_FILES)

# ---- check -----------------------------------------------------------------------------------
foreach(scenario f16_velocity_body_rate f16_velocity_body_rate_bounds f16_velocity_attitude lynx_hover
                 lynx_hover_velocity_only f16_gust_L1750 f16_far_initial_conditions lynx_hover_gauss_markov
                 f16_saturation f16_gust_monte_carlo)
  nlhinf_cli_test("check accepts the shipped scenario ${scenario}.toml"
    ARGS check ${_scenarios}/${scenario}.toml STDOUT "^ok\n$" STDERR "^$")
endforeach()
nlhinf_cli_test("check accepts the example scenario of docs/cli.md (every key of the contract)"
  ARGS check ${_cli_data}/contract_example.toml STDOUT "^ok\n$" STDERR "^$")
nlhinf_cli_test("check accepts an open_loop scenario (valid to run, nothing to design)"
  ARGS check ${_bad}/open_loop_design.toml STDOUT "^ok\n$")
# The bad scenarios (exit code, file:line:col, key, message, no output) are the table-driven corpus
# at the end of this file; every one of them runs against check as well.

# ---- design ----------------------------------------------------------------------------------
nlhinf_cli_test("design of the paper's printed F-16 gains: lambda_max_bar = +0.2674, bound 0.8165, feasible 0 (ERRATA Sec. VII.D)"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml
  STDOUT "^# nlhinf ${PROJECT_VERSION}\n" "\n${_design_header}\n[^\n]+\n$"
  STDERR "^warning: the certificate is not negative definite: lambda_max_bar = 0\\.2674"
  CSV_ROWS 1
  CSV "mode=^velocity_body_rate$" "design=^given$" "gamma=^2$" "rho_u=^1$"
      "c_sigma_bar=^0\\.0356$" "c_omega_bar=^0\\.0281$" "c_omega_eps_bar=^$" "c_eta_bar=^$" "c_eta=^$"
      "lambda_max_bar=^0\\.2674" "bound_c_sigma_bar=^0\\.81649658" "bound_c_omega_bar=^inf$"
      "bound_c_omega_eps_bar=^$" "lambda_max=^1066[0-9][0-9][0-9][0-9]\\." "J=^0\\.04535" "feasible=^0$")

nlhinf_cli_test("design bounds, F-16 mode 1: c_sigma_bar = 1.1 x 0.8165, c_omega_bar = 1.1 x 3.3101 (Eq. 30), feasible"
  ARGS design ${_scenarios}/f16_velocity_body_rate_bounds.toml STDERR "^$"
  CSV "design=^bounds$" "c_sigma_bar=^0\\.8981" "bound_c_sigma_bar=^0\\.81649658" "c_omega_bar=^3\\.6411"
      "bound_c_omega_bar=^3\\.3101" "c_omega_eps_bar=^$" "lambda_max_bar=^-" "lambda_max=^-" "feasible=^1$")
nlhinf_cli_test("design bounds in physical units, F-16 mode 1: c_sigma = 1.1 x 20.601, c_omega = 1.1 x 1.0342e6 (ERRATA table)"
  ARGS design ${_scenarios}/f16_velocity_body_rate_bounds.toml --set "controller.gains=\"physical\""
  CSV "c_sigma=^22\\.66" "c_omega=^11376[0-9][0-9]\\." "lambda_max=^-" "feasible=^1$")
nlhinf_cli_test("design bounds, F-16 velocity_attitude: c_omega_eps_bar = 1.1 x 3.6276 (Eq. 43a), c_omega_bar = 1.1 x 5.1854 (Eq. 43c), feasible"
  ARGS design ${_scenarios}/f16_velocity_attitude.toml STDERR "^$"
  CSV "mode=^velocity_attitude$" "c_sigma_bar=^0\\.8981" "bound_c_omega_eps_bar=^3\\.6275"
      "c_omega_eps_bar=^3\\.9903" "bound_c_omega_bar=^5\\.1853" "c_omega_bar=^5\\.7039" "c_eta_bar=^[0-9]"
      "c_eta=^[0-9]" "feasible=^1$")
nlhinf_cli_test("design bounds, Lynx hover: c_sigma_bar = 1.1 x 0.8165 (Eq. 53), c_omega_bar = 1.1 x 4.0777 (Eq. 49 corrected), feasible"
  ARGS design ${_scenarios}/lynx_hover.toml STDERR "^$"
  CSV "mode=^hover$" "c_sigma_bar=^0\\.8981" "bound_c_sigma_bar=^0\\.81649658" "c_omega_eps_bar=^3\\.9903"
      "bound_c_omega_bar=^4\\.0777" "c_omega_bar=^4\\.4855" "feasible=^1$")
nlhinf_cli_test("design bounds, Lynx hover velocity loop only: c_sigma_bar = 1.1 x 0.8165 (Eq. 53), no rate gains, feasible"
  ARGS design ${_scenarios}/lynx_hover_velocity_only.toml STDERR "^$"
  CSV "mode=^hover_velocity_only$" "c_sigma_bar=^0\\.8981" "c_omega_bar=^$" "c_omega_eps_bar=^$"
      "bound_c_omega_bar=^$" "J=^0\\.8981" "feasible=^1$")
nlhinf_cli_test("design -o writes the same bytes as stdout"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml -o @WORK@/out.csv
  STDOUT "^$" FILES out.csv RERUN design ${_scenarios}/f16_velocity_body_rate.toml COMPARE out.csv)
nlhinf_cli_test("design -o - writes to stdout"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml -o - STDOUT "\n${_design_header}\n" NO_FILES)
nlhinf_cli_test("design -o replaces an existing file"
  ARGS design ${_scenarios}/f16_velocity_body_rate_bounds.toml -o @WORK@/out.csv
  SEED out.csv SEED_REPLACED FILES out.csv CSV_FILE out.csv CSV "feasible=^1$")
nlhinf_cli_test("design is deterministic: two runs print identical bytes"
  ARGS design ${_scenarios}/f16_velocity_attitude.toml
  RERUN design ${_scenarios}/f16_velocity_attitude.toml COMPARE stdout)
nlhinf_cli_test("numbers print in shortest round-trip form: rho_u = 0.1 prints as 0.1"
  ARGS design ${_scenarios}/f16_velocity_body_rate_bounds.toml --set controller.rho_u=0.1
  STDOUT "# set: controller.rho_u=0.1\n" CSV "rho_u=^0\\.1$" "feasible=^1$")
nlhinf_cli_test("--set overrides a key of the vehicle file"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml --set vehicle.mass=700 --set "trim.velocity=[400, 0, 0]"
  CSV "c_sigma_bar=^0\\.0356$" "bound_c_sigma_bar=^0\\.81649658")

# ---- run -------------------------------------------------------------------------------------
set(_run_header "t,u,v,w,p,q,r,U,V,W,P,Q,R,eta,eps1,eps2,eps3,fx,fy,fz,l,m,n,dx,dy,dz,dl,dm,dn,gu,gv,gw,gp,gq,gr,h1,E")
set(_gust ${_scenarios}/f16_gust_L1750.toml)
nlhinf_cli_test("run f16_gust_L1750 (0.2 s): metadata, the run CSV header of docs/cli.md, 21 rows from t = 0 at the trim"
  ARGS run ${_gust} --set simulation.duration=0.2
  STDOUT "^# nlhinf ${PROJECT_VERSION}\n# scenario: [^\n]*f16_gust_L1750.toml\n# set: simulation.duration=0.2\n"
         "\n# mode: velocity_body_rate, design: bounds[^\n]*c_sigma_bar = 0\\.8981[^\n]*\\(certified\\)\n"
         "\n# disturbance: dryden[^\n]*L_w = 1750 ft, sigma_w = 21 ft/s \\(Eq\\. 55\\)[^\n]*seed 1\n"
         "\n# integrator: exponential_rk4_gust, 2 steps per 0\\.01 s hold" "\n${_run_header}\n0,0,0,0,0,0,0,500,20,2,0\\.1,0\\.1,0\\.1,1,0,0,0,"
         "\n0\\.2,[^\n]+\n$"
  STDERR "^run: 0\\.2 s, 21 output rows, units imperial \\(slug, ft, s, lbf; angles in rad\\)\n" "rms h1 = [0-9]" "L2 gain \\(normalized[^\n]*= [0-9.]+; open loop \\(u = 0, same gusts\\) = [0-9]"
         "integrator statistics: 40 steps, 360 right-hand sides, 20 segments \\(18 right-hand sides per segment\\)" "wall time: "
  CSV_ROWS 21
  CSV "t=^0$" "u=^0$" "U=^500$" "P=^0\\.1$" "eta=^1$" "eps1=^0$" "fx=^0$" "dx=^0$" "gu=^0$" "gr=^0$" "h1=^0$" "E=^0$")
nlhinf_cli_test("run -o writes the same bytes as stdout, and the same seed gives a byte-identical CSV"
  ARGS run ${_gust} --set simulation.duration=0.1 -o @WORK@/out.csv STDOUT "^$" FILES out.csv
  RERUN run ${_gust} --set simulation.duration=0.1 COMPARE out.csv)
nlhinf_cli_test("run: different seeds give different gusts (different CSVs)"
  ARGS run ${_gust} --set simulation.duration=0.1 --set gust.seed=1
  RERUN run ${_gust} --set simulation.duration=0.1 --set gust.seed=2 COMPARE differ)
nlhinf_cli_test("run with CVODE: the same scenario and seed give the same bytes (adams, restarted at every hold)"
  ARGS run ${_gust} --set simulation.duration=0.05 --set "simulation.method=\"adams\""
  STDOUT "\n# integrator: adams \\(CVODE\\), rtol = 1e-08, atol = 1e-10" STDERR "5 segments"
  RERUN run ${_gust} --set simulation.duration=0.05 --set "simulation.method=\"adams\"" COMPARE stdout)
nlhinf_cli_test("run: integrator failure (simulation.max_steps = 10) is exit 5 naming the time reached, and writes no file"
  ARGS run ${_gust} --set simulation.max_steps=10 -o @WORK@/out.csv EXIT 5 STDOUT "^$"
  STDERR "^error: [^\n]*f16_gust_L1750.toml${_position}simulation: the integrator failed at t = [0-9.e-]+ s \\(of 60 s\\): the step budget \\(simulation.max_steps\\) was used up.*raise simulation.max_steps \\(10\\)\n$"
  NO_FILES)
nlhinf_cli_test("run: CVODE failure (max_steps = 10) is exit 5 with CVODE's flag, and leaves an existing file untouched"
  ARGS run ${_gust} --set simulation.max_steps=10 --set "simulation.method=\"bdf\"" -o @WORK@/out.csv EXIT 5
  STDERR "integrator failed at t = [0-9.e-]+ s \\(of 60 s\\).*CVODE flag -1" SEED out.csv FILES out.csv)
nlhinf_cli_test("run needs simulation.duration: a design-only scenario is exit 3 naming the key"
  ARGS run ${_scenarios}/f16_velocity_body_rate.toml -o @WORK@/out.csv EXIT 3
  STDERR "f16_velocity_body_rate.toml:1:1: simulation.duration: required key is missing" NO_FILES)
nlhinf_cli_test("run: Dryden at hover is exit 3 naming gust.model (ERRATA 13)"
  ARGS run ${_scenarios}/lynx_hover.toml --set "gust.model=\"dryden\"" --set gust.scale_length=1750
       --set simulation.duration=1 -o @WORK@/out.csv EXIT 3
  STDERR "--set gust.model: the Dryden gust model is undefined at hover.*gauss_markov" NO_FILES)
nlhinf_cli_test("run f16_far_initial_conditions (Fig. 6): deterministic CVODE BDF, d = 0, gust columns empty, E decays"
  ARGS run ${_scenarios}/f16_far_initial_conditions.toml --set simulation.duration=0.05
  STDOUT "\n# disturbance: none \\(d = 0\\)\n" "\n# integrator: bdf \\(CVODE\\)"
  STDERR "L2 gain [^\n]*= n/a\n" STDERR_NOT "open loop \\(u = 0"
  CSV_ROWS 51 CSV "u=^500$" "v=^-300$" "U=^1000$" "p=^0\\.5$" "dx=^0$" "gu=^$" "gr=^$" "E=^[0-9]" "h1=^[0-9]")
nlhinf_cli_test("run f16_velocity_attitude: q(0) from initial.attitude_deg (3-2-1 quaternion above Eq. 34), attitude error reported"
  ARGS run ${_scenarios}/f16_velocity_attitude.toml --set simulation.duration=0.02
  STDERR "attitude angle D = [0-9.e-]+ deg"
  CSV "eta=^0\\.9437" "eps1=^0\\.2685" "P=^0\\.2$" "E=^[0-9]")
nlhinf_cli_test("run lynx_hover_velocity_only (Fig. 7): sigma(0) = 100 ft/s, omega(0) = 0.1 rad/s, u_omega = 0"
  ARGS run ${_scenarios}/lynx_hover_velocity_only.toml --set simulation.duration=0.05
  STDOUT "\n# mode: hover_velocity_only" "\n# integrator: adams \\(CVODE\\), rtol = 1e-10"
  CSV "u=^100$" "w=^100$" "r=^0\\.1$" "U=^100$" "l=^0$" "m=^0$" "n=^0$" "eta=^1$" "E=^[0-9]")
# The sampled-data controller (docs/simulation.md, "Sampled-data controller"): where saturation
# breaks the paper's global-stability claim. The same certified F-16 design from the same large
# initial error: the continuous law and the unbounded 500 Hz controller recover, the one limited to
# 200 ft*lbf per axis does not (its rate error falls to 0.37 rad/s by 20 s, then grows).
set(_saturation ${_scenarios}/f16_saturation.toml)
nlhinf_cli_test("run f16_saturation (60 s): the 500 Hz controller limited to 200 ft*lbf does not recover the spinning trim"
  ARGS run ${_saturation} --set simulation.duration=60
  STDOUT "\n# controller: sampled-data controller at 500 Hz \\(zero-order hold\\), saturation [^\n]*\\[200, 200, 200\\] ft\\*lbf\n"
         "\n# integrator: rk4_hold, [0-9]+ substeps per segment \\(0\\.5 s holds cut at the 0\\.002 s samples\\)"
  STDERR "30001 samples, [1-9][0-9]* saturated, 0 rejected" "final: \\|sigma\\| = [0-9.]+ ft/s, \\|omega\\| = 0\\.[3-9][0-9]* rad/s"
  CSV "l=^-200$" "m=^200$" "n=^-200$" "p=^0\\.3$")
nlhinf_cli_test("run f16_saturation without limits: the same 500 Hz controller recovers (|omega| below 1e-6 rad/s at 60 s)"
  ARGS run ${_saturation} --set simulation.duration=60 --set "controller.limits.moment=[1e12, 1e12, 1e12]" -o @WORK@/out.csv
  STDERR "30001 samples, 0 saturated, 0 rejected" "final: \\|sigma\\| = [0-9.]+e-[0-9]+ ft/s, \\|omega\\| = [0-9.]+e-(0[6-9]|[1-9][0-9]) rad/s"
  FILES out.csv)
nlhinf_cli_test("run f16_saturation's design and initial error with the continuous law: recovers (|omega| below 1e-6 rad/s at 60 s)"
  ARGS run ${_scenarios}/f16_velocity_body_rate.toml --set controller.rho_sigma=0.01 --set controller.rho_omega=0.01
       --set "controller.design=\"min_energy\"" --set controller.beta=-1e-5 --set "initial.velocity_error=[50, -20, 10]"
       --set "initial.rate_error=[0.3, -0.3, 0.3]" --set simulation.duration=60 -o @WORK@/out.csv
  STDERR "final: \\|sigma\\| = [0-9.]+e-[0-9]+ ft/s, \\|omega\\| = [0-9.]+e-(0[6-9]|[1-9][0-9]) rad/s"
  STDERR_NOT "controller: sampled" FILES out.csv)

nlhinf_cli_test("run lynx_hover_gauss_markov: the Gauss-Markov outputs are the disturbance, gust velocity columns empty"
  ARGS run ${_scenarios}/lynx_hover_gauss_markov.toml --set simulation.duration=0.05
  STDOUT "\n# disturbance: gauss_markov \\(body-axis force and moment\\), rms force \\[200, 200, 200\\] lbf"
  STDERR "open loop \\(u = 0, same gusts\\) = [0-9]"
  CSV_ROWS 6 CSV "gu=^$" "gr=^$" "dx=^0$" "E=^0$")
nlhinf_cli_test("run of an open_loop scenario: u = 0, no Lyapunov function (E empty), no twin"
  ARGS run ${_bad}/open_loop_design.toml --set simulation.duration=0.01 --set simulation.output_step=0.005
  STDOUT "\n# mode: open_loop \\(u = 0\\)" STDERR_NOT "open loop \\(u = 0"
  CSV_ROWS 3 CSV "fx=^0$" "E=^$")
nlhinf_cli_test("run: initial.attitude_deg sets q(0) in every mode, also where the law does not read it (mode 1)"
  ARGS run ${_scenarios}/f16_far_initial_conditions.toml --set simulation.duration=0.01 --set "initial.attitude_deg=[1, 2, 3]"
  STDERR_NOT "warning" CSV "eta=^0\\.99947" "eps1=^0\\.00826" "eps3=^0\\.02601")

# ---- linearize -------------------------------------------------------------------------------
nlhinf_cli_test("linearize prints the header and 108 rows: A, B1, B2 of Eq. (15), 36 entries each"
  ARGS linearize ${_scenarios}/f16_velocity_body_rate.toml
  STDOUT "\nmatrix,row,col,value\nA,0,0,0\nA,0,1,0\\.1\nA,0,2,-0\\.1\n" "\nB1,0,0,0\\.00157" "\nB2,5,5,[0-9]" "\nB2,5,5,[^\n]+\n$"
  STDOUT_NOT ",-0\n" CSV_ROWS 108)
nlhinf_cli_test("linearize -o writes the same bytes as stdout"
  ARGS linearize ${_scenarios}/lynx_hover.toml -o @WORK@/lin.csv
  FILES lin.csv RERUN linearize ${_scenarios}/lynx_hover.toml COMPARE lin.csv)

# ---- margins and [plant] -------------------------------------------------------------------------
nlhinf_cli_test("margins prints the metadata, the header and 7 rows: fx, fy, fz, l, m, n, all"
  ARGS margins ${_scenarios}/lynx_hover.toml
  STDOUT "\n# units: imperial" "\n# loop: mode hover at the trim, broken at the plant input \\(9 states"
         "\n# plant: the model, ideal actuators, delay 0 s\n" "\n# closed loop: stable"
         "\nloop,crossover_rad_s,phase_margin_deg,gain_margin_db,gain_margin_low_db,delay_margin_s,disk_alpha,disk_gain_margin_db,disk_phase_margin_deg\nfx,"
         "\nall,,,,,[0-9.e-]+,[0-9.]+,[0-9.]+,[0-9.]+\n$"
  STDERR_NOT "warning" CSV_ROWS 7 CSV "loop=^fx$" "phase_margin_deg=^(90|89\\.9999)" "gain_margin_db=^inf$" "gain_margin_low_db=^-inf$")
nlhinf_cli_test("margins -o writes the same bytes as stdout, with a plant that has actuators and a delay"
  ARGS margins ${_scenarios}/lynx_hover.toml --set plant.actuator_time_constant=0.005 --set plant.delay=0.0002 -o @WORK@/m.csv
  FILES m.csv RERUN margins ${_scenarios}/lynx_hover.toml --set plant.actuator_time_constant=0.005 --set plant.delay=0.0002
  COMPARE m.csv)
nlhinf_cli_test("margins of a loop that the delay destabilizes: the rows, and a warning that they do not apply"
  ARGS margins ${_scenarios}/lynx_hover.toml --set plant.delay=0.01
  STDOUT "\n# closed loop: NOT stable" STDERR "warning: the linearized closed loop is not stable" CSV_ROWS 7)
nlhinf_cli_test("run with actuators and a delay: rk4_hold by default, the plant in the metadata"
  ARGS run ${_scenarios}/lynx_hover_gauss_markov.toml --set simulation.duration=0.2 --set plant.delay=0.0002
       --set plant.actuator_time_constant=0.0001
  STDOUT "\n# integrator: rk4_hold[^\n]*the default with a gust and actuators, a delay or sensor errors \\(\\[plant\\], \\[sensor\\]\\)"
       "\n# plant: the model, actuators fx: tau = 1e-04 s; fy: tau = 1e-04 s;[^\n]*, delay 2e-04 s\n")
nlhinf_cli_test("sweep of the shipped Monte Carlo scenario: the drawn keys, the sample, then the usual columns"
  ARGS sweep ${_scenarios}/f16_gust_monte_carlo.toml --set sweep.samples=2 --set simulation.duration=0.05
  STDOUT "\n# sweep: 2 points\nplant.inertia_scale,plant.mass_scale,sample,seed,design,c_sigma_bar,"
         ",bounded,dissipation_margin\n[0-9.]+,[0-9.]+,1,1,bounds,[^\n]*,ok,[^\n]*,1,[0-9.e-]+\n[0-9.]+,[0-9.]+,2,1,bounds,")
nlhinf_cli_test("run with a plant delay and an exponential integrator is exit 3 naming simulation.method, no file"
  ARGS run ${_scenarios}/lynx_hover_gauss_markov.toml --set plant.delay=0.0002
       --set "simulation.method=\"exponential_rk4_gust\"" -o @WORK@/out.csv EXIT 3
  STDERR "--set simulation.method: exponential_rk4_gust linearizes the loop without actuators, a delay or sensor errors" NO_FILES)
nlhinf_cli_test("run with plant.mass_scale: the summary gives the peak demand as force, load factor and moment"
  ARGS run ${_gust} --set simulation.duration=0.5 --set plant.mass_scale=1.1 -o @WORK@/out.csv
  STDERR "\n  peak demand: \\|u_sigma\\| = [0-9.e+]+ lbf \\(load factor \\|u_sigma\\|/\\(m_s g\\) = [0-9.e+]+\\), \\|u_omega\\| = [0-9.e+]+ ft\\*lbf\n"
  FILES out.csv)

# ---- output failures -------------------------------------------------------------------------
nlhinf_cli_test("-o into a missing folder is a file I/O error (exit 6) naming the path, and creates nothing"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml -o @WORK@/missing/out.csv EXIT 6
  STDERR "^error: cannot write output file '[^']*/missing/out.csv': No such file or directory\n$" NO_FILES)
nlhinf_cli_test("-o naming a folder is a file I/O error (exit 6)"
  ARGS design ${_scenarios}/f16_velocity_body_rate.toml -o @WORK@ EXIT 6
  STDERR "cannot write output file '.*': is a directory" NO_FILES)
nlhinf_cli_test("a failing design leaves an existing output file untouched"
  ARGS design ${_bad}/gamma_not_above_rho_u.toml -o @WORK@/out.csv EXIT 3
  SEED out.csv FILES out.csv)

# ---- bad inputs: the table-driven corpus tests/data/bad/*.toml ------------------------------------
# Each file says what is wrong with it and what must happen (tests/data/bad/README.md); it runs
# against every command its "# commands:" line names (default: check, run -o, design -o) and
# bad_input.cmake checks the exit code, every expected "FILE:LINE:COL: KEY: message" line, that
# stderr holds only error lines and stdout nothing, and that the output folder stays empty. Adding a
# case is adding a file (re-run cmake: the glob is CONFIGURE_DEPENDS).
file(GLOB _bad_cases CONFIGURE_DEPENDS "${_bad}/*.toml")
list(LENGTH _bad_cases _bad_count)
if(_bad_count LESS 40)
  message(FATAL_ERROR "the bad-input corpus has ${_bad_count} cases, at least 40 are expected")
endif()
foreach(case_file IN LISTS _bad_cases)
  get_filename_component(case_name "${case_file}" NAME)
  # Lines as a list: ';' and brackets would split or join list elements, so they are masked.
  file(READ "${case_file}" case_text)
  string(REPLACE ";" "<semicolon>" case_text "${case_text}")
  string(REPLACE "[" "<lb>" case_text "${case_text}")
  string(REPLACE "]" "<rb>" case_text "${case_text}")
  string(REPLACE "\n" ";" directives "${case_text}")
  list(FILTER directives INCLUDE REGEX "^# (case|commands|timeout|expect)")
  set(description "")
  set(commands check run design)
  set(timeout 30)
  set(expects 0)
  foreach(line IN LISTS directives)
    if(line MATCHES "^# case: (.+)$")
      string(REPLACE "<lb>" "[" description "${CMAKE_MATCH_1}")
      string(REPLACE "<rb>" "]" description "${description}")
      if(description MATCHES "<semicolon>")
        message(FATAL_ERROR "${case_file}: ';' cannot be part of a test name")
      endif()
    elseif(line MATCHES "^# commands: (.+)$")
      separate_arguments(commands UNIX_COMMAND "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^# timeout: ([0-9]+)$")
      set(timeout "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^# expect(<lb>[a-z]+<rb>)?: ")
      math(EXPR expects "${expects} + 1")
    endif()
  endforeach()
  if(description STREQUAL "" OR expects EQUAL 0)
    message(FATAL_ERROR "${case_file}: a bad-input case needs a '# case:' line and at least one '# expect:' line")
  endif()
  foreach(command IN LISTS commands)
    if(NOT command MATCHES "^(check|run|design|sweep|margins|linearize)$")
      message(FATAL_ERROR "${case_file}: unknown command '${command}' in '# commands:'")
    endif()
    set(shown_command "${command}")
    if(NOT command STREQUAL "check")
      set(shown_command "${command} -o")
    endif()
    string(REGEX REPLACE "\\.toml$" "" id "${case_name}")
    set(test_name "cli: bad input ${case_name}, ${shown_command}: ${description}")
    add_test(NAME "${test_name}"
             COMMAND ${CMAKE_COMMAND} -DNLHINF=$<TARGET_FILE:nlhinf_app> -DCASE_FILE=${case_file}
                     -DVERB=${command} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/bad_${id}_${command}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
    set_tests_properties("${test_name}" PROPERTIES TIMEOUT ${timeout})
  endforeach()
endforeach()

# ---- the format documents ---------------------------------------------------------------------------
foreach(doc scenario csv)
  if(doc STREQUAL "scenario")
    set(name "cli: docs/scenario-format.md documents every key of the schema, and its complete examples pass check")
  else()
    set(name "cli: docs/csv-format.md documents every column and metadata line of design, run, sweep, linearize and margins")
  endif()
  add_test(NAME "${name}"
           COMMAND ${CMAKE_COMMAND} -DNLHINF=$<TARGET_FILE:nlhinf_app> -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/doc_${doc} -DMODE=${doc}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/doc_check.cmake)
endforeach()
