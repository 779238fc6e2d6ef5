# Tests of core/coordination: one executable per file, every TEST_CASE one CTest entry.
foreach(t assignment roles_tasks context uem event_policy budget coordinate striker budget_phase)
  tacit_add_test(coord_${t} SOURCES test_${t}.cpp LIBS tacit_core_coordination
                 LABELS coordination)
endforeach()
