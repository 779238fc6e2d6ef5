# Tests of core/world (Psi, delta, f). Every test is deterministic (fixed seeds, no timing).
foreach(t rng fast_normal dbscan ball_filter obstacle_tracker self_locator local_model teammate_model
          world_merge common_algorithms)
  tacit_add_test(test_world_${t} SOURCES test_${t}.cpp LIBS tacit_core_world)
endforeach()
