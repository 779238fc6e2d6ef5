# As all_seeing.yaml, and every robot also detects every robot in every frame without noise,
# false positives or jersey mistakes: the obstacle views then differ only through each robot's
# own pose estimate (the observations are robot-relative). The control for the paper's open
# question in docs/results.md.
perception:
  camera_half_fov: 3.14159
  obstacle_range: 11.0
  obstacle_detect_near: 1.0
  obstacle_detect_far: 1.0
  obstacle_range_noise_base: 0.0
  obstacle_range_noise_per_metre: 0.0
  obstacle_bearing_noise: 0.0
  obstacle_false_positive_rate: 0.0
  kind_range: 11.0
  kind_correct_probability: 1.0
