# Every robot sees every robot on the field: a 360-degree camera sector (camera_half_fov = pi)
# with an obstacle range beyond the field diagonal (10.8 m on the 9 x 6 m field). Detection
# probabilities and every noise figure stay the defaults (tacit-sim params --defaults), so the
# robots' obstacle views still differ by noise, misses and false positives, but no longer by
# what each one happens to look at. Used for the paper's open question in docs/results.md:
#   tacit-sim match --modes event,event-elvd --params examples/soccer/params/all_seeing.yaml ...
perception:
  camera_half_fov: 3.14159
  obstacle_range: 11.0
