# Tests of examples/soccer (simulator, perception, behaviour, metrics, reports, match runner).
# Deterministic: fixed seeds, statistical bounds where random, no timing assertions.
foreach(t world perception behaviour opponents metrics report snapshot_svg match)
  tacit_add_test(test_soccer_${t} SOURCES test_${t}.cpp LIBS tacit_soccer LABELS soccer)
endforeach()
