# Tests of examples/soccer (simulator, perception, behaviour, metrics, reports, match runner).
# Deterministic: fixed seeds, statistical bounds where random, no timing assertions.
foreach(t world perception behaviour opponents metrics report snapshot_svg match sweep duel skills params
        shot_outcomes)
  tacit_add_test(test_soccer_${t} SOURCES test_${t}.cpp LIBS tacit_soccer LABELS soccer)
endforeach()

# tacit-sim end to end: a tiny experiment (2 modes x 2 matches, 12 s of play, 2 jobs) and a
# snapshot; the result files must exist and parse (cmake -E cat fails on a missing file).
set(_sim_out ${CMAKE_CURRENT_BINARY_DIR}/tacit_sim_smoke)
add_test(NAME tacit_sim_match_smoke
         COMMAND tacit-sim match --modes event,event-elvd --matches 2 --minutes 0.2 --jobs 2
                 --seed 5 --out ${_sim_out} --trace ${_sim_out}/traces --trace-every 15)
add_test(NAME tacit_sim_match_files
         COMMAND ${CMAKE_COMMAND} -E cat ${_sim_out}/results.json ${_sim_out}/results.md
                 ${_sim_out}/overlap.svg ${_sim_out}/traces/event-0.jsonl)
add_test(NAME tacit_sim_snapshot_smoke
         COMMAND tacit-sim snapshot --mode event-vd --seed 5 --at 10 --robot 2 --minutes 0.5
                 --out ${_sim_out}/snapshot.svg)
add_test(NAME tacit_sim_bad_mode COMMAND tacit-sim match --modes no-such-mode --matches 1
                                         --out ${_sim_out}/bad)
set_tests_properties(tacit_sim_match_smoke PROPERTIES FIXTURES_SETUP tacit_sim_files LABELS soccer)
set_tests_properties(tacit_sim_match_files PROPERTIES FIXTURES_REQUIRED tacit_sim_files
                     LABELS soccer)
set_tests_properties(tacit_sim_snapshot_smoke PROPERTIES LABELS soccer)
set_tests_properties(tacit_sim_bad_mode PROPERTIES WILL_FAIL TRUE LABELS soccer)

# tacit-sim sweep end to end: 2 modes x 2 loss levels x 1 match of 12 s (Bernoulli) and the same
# with Gilbert-Elliott bursts; the files must exist. Bad --loss / --burst must fail.
set(_sweep_out ${CMAKE_CURRENT_BINARY_DIR}/tacit_sim_sweep_smoke)
add_test(NAME tacit_sim_sweep_smoke
         COMMAND tacit-sim sweep --modes event,tacit --loss 0,50 --matches 1 --minutes 0.2
                 --jobs 2 --seed 5 --out ${_sweep_out})
add_test(NAME tacit_sim_sweep_files
         COMMAND ${CMAKE_COMMAND} -E cat ${_sweep_out}/sweep.json ${_sweep_out}/sweep.svg)
add_test(NAME tacit_sim_sweep_burst_smoke
         COMMAND tacit-sim sweep --modes event --loss 0,40 --burst r=0.25 --matches 1
                 --minutes 0.2 --seed 5 --out ${_sweep_out}/burst)
add_test(NAME tacit_sim_sweep_bad_loss COMMAND tacit-sim sweep --modes event --loss 0,120
                                               --matches 1 --out ${_sweep_out}/bad)
add_test(NAME tacit_sim_sweep_bad_burst COMMAND tacit-sim sweep --modes event --loss 0,40
                                                --burst p=0.1 --matches 1 --out ${_sweep_out}/bad)
set_tests_properties(tacit_sim_sweep_smoke PROPERTIES FIXTURES_SETUP tacit_sweep_files
                     LABELS soccer)
set_tests_properties(tacit_sim_sweep_files PROPERTIES FIXTURES_REQUIRED tacit_sweep_files
                     LABELS soccer)
set_tests_properties(tacit_sim_sweep_burst_smoke PROPERTIES LABELS soccer)
set_tests_properties(tacit_sim_sweep_bad_loss tacit_sim_sweep_bad_burst PROPERTIES WILL_FAIL TRUE
                     LABELS soccer)

# tacit-sim duel and league end to end: tiny series (12 s of play); the files must exist, duel.json
# must be byte-identical for --jobs 1 and --jobs 2, and bad arguments must exit with 2.
set(_duel_out ${CMAKE_CURRENT_BINARY_DIR}/tacit_sim_duel_smoke)
add_test(NAME tacit_sim_duel_jobs1
         COMMAND tacit-sim duel --home tacit --away event --matches 2 --minutes 0.2 --jobs 1
                 --seed 5 --out ${_duel_out}/j1)
add_test(NAME tacit_sim_duel_jobs2
         COMMAND tacit-sim duel --home tacit --away event --matches 2 --minutes 0.2 --jobs 2
                 --seed 5 --out ${_duel_out}/j2)
add_test(NAME tacit_sim_duel_same_for_any_jobs
         COMMAND ${CMAKE_COMMAND} -E compare_files ${_duel_out}/j1/duel.json
                 ${_duel_out}/j2/duel.json)
add_test(NAME tacit_sim_duel_files
         COMMAND ${CMAKE_COMMAND} -E cat ${_duel_out}/j1/duel.md)
add_test(NAME tacit_sim_league_smoke
         COMMAND tacit-sim league --modes event,tacit,perfect --matches 2 --minutes 0.2 --jobs 2
                 --seed 5 --out ${_duel_out}/league)
add_test(NAME tacit_sim_league_files
         COMMAND ${CMAKE_COMMAND} -E cat ${_duel_out}/league/league.json
                 ${_duel_out}/league/league.md ${_duel_out}/league/league.svg)
set_tests_properties(tacit_sim_duel_jobs1 tacit_sim_duel_jobs2 PROPERTIES
                     FIXTURES_SETUP tacit_duel_files LABELS soccer)
set_tests_properties(tacit_sim_duel_same_for_any_jobs tacit_sim_duel_files PROPERTIES
                     FIXTURES_REQUIRED tacit_duel_files LABELS soccer)
set_tests_properties(tacit_sim_league_smoke PROPERTIES FIXTURES_SETUP tacit_league_files
                     LABELS soccer)
set_tests_properties(tacit_sim_league_files PROPERTIES FIXTURES_REQUIRED tacit_league_files
                     LABELS soccer)
# Usage errors exit with 2 (not a crash, not 1): an odd K, an unknown mode, an unknown option.
file(WRITE ${_duel_out}/bad_params.yaml "ball:\n  bogus: 1\n")
foreach(_bad "duel --home tacit --away event --matches 3 --out ${_duel_out}/bad"
             "match --params ${_duel_out}/bad_params.yaml --matches 1 --out ${_duel_out}/bad"
             "duel --home tacit --away no-such-mode --out ${_duel_out}/bad"
             "league --modes event --matches 2 --out ${_duel_out}/bad"
             "league --no-such-option --out ${_duel_out}/bad"
             "match --modes no-such-mode --matches 1 --out ${_duel_out}/bad"
             "sweep --modes nope --loss 0 --matches 1 --out ${_duel_out}/bad"
             "sweep --modes event --loss 0,120 --matches 1 --out ${_duel_out}/bad")
  string(MAKE_C_IDENTIFIER "${_bad}" _name)
  string(SUBSTRING "${_name}" 0 40 _name)
  add_test(NAME tacit_sim_exit2_${_name}
           COMMAND sh -c "\"$<TARGET_FILE:tacit-sim>\" ${_bad}; test $? -eq 2")
  set_tests_properties(tacit_sim_exit2_${_name} PROPERTIES LABELS soccer)
endforeach()

# --params with the defaults written by `tacit-sim params --defaults` gives the same match.
add_test(NAME tacit_sim_params_defaults
         COMMAND tacit-sim params --defaults --out ${_duel_out}/defaults.yaml)
add_test(NAME tacit_sim_params_match
         COMMAND tacit-sim match --modes event --matches 1 --minutes 0.2 --seed 5
                 --params ${_duel_out}/defaults.yaml --out ${_duel_out}/with_params)
add_test(NAME tacit_sim_params_match_plain
         COMMAND tacit-sim match --modes event --matches 1 --minutes 0.2 --seed 5
                 --out ${_duel_out}/without_params)
add_test(NAME tacit_sim_params_same_results
         COMMAND ${CMAKE_COMMAND} -E compare_files ${_duel_out}/with_params/results.md
                 ${_duel_out}/without_params/results.md)
set_tests_properties(tacit_sim_params_defaults PROPERTIES FIXTURES_SETUP tacit_params_file
                     LABELS soccer)
set_tests_properties(tacit_sim_params_match PROPERTIES FIXTURES_REQUIRED tacit_params_file
                     FIXTURES_SETUP tacit_params_runs LABELS soccer)
set_tests_properties(tacit_sim_params_match_plain PROPERTIES FIXTURES_SETUP tacit_params_runs
                     LABELS soccer)
set_tests_properties(tacit_sim_params_same_results PROPERTIES FIXTURES_REQUIRED tacit_params_runs
                     LABELS soccer)

# --agent-params: the defaults written by `tacit-sim agent-params --defaults` run a match; a file
# with a refused value fails with exit 2 (the message names the key).
set(_agent_out ${CMAKE_CURRENT_BINARY_DIR}/tacit_sim_agent_params)
file(WRITE ${_agent_out}/bad_agent_params.yaml "striker:\n  stay_bonus: -1\n")
add_test(NAME tacit_sim_agent_params_defaults
         COMMAND tacit-sim agent-params --defaults --out ${_agent_out}/agent.yaml)
add_test(NAME tacit_sim_agent_params_match
         COMMAND tacit-sim match --modes tacit --matches 1 --minutes 0.1 --jobs 1 --seed 5
                 --agent-params ${_agent_out}/agent.yaml --out ${_agent_out}/match)
add_test(NAME tacit_sim_agent_params_bad
         COMMAND tacit-sim match --modes tacit --matches 1 --minutes 0.1
                 --agent-params ${_agent_out}/bad_agent_params.yaml --out ${_agent_out}/bad)
add_test(NAME tacit_sim_agent_params_bad_exit2
         COMMAND sh -c "\"$<TARGET_FILE:tacit-sim>\" match --modes tacit --matches 1 --minutes 0.1 \
--agent-params ${_agent_out}/bad_agent_params.yaml --out ${_agent_out}/bad; test $? -eq 2")
set_tests_properties(tacit_sim_agent_params_defaults PROPERTIES
                     FIXTURES_SETUP tacit_agent_params_file LABELS soccer)
set_tests_properties(tacit_sim_agent_params_match PROPERTIES
                     FIXTURES_REQUIRED tacit_agent_params_file LABELS soccer)
set_tests_properties(tacit_sim_agent_params_bad PROPERTIES WILL_FAIL TRUE LABELS soccer)
set_tests_properties(tacit_sim_agent_params_bad_exit2 PROPERTIES LABELS soccer)
