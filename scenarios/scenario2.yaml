# Scenario 2 of the paper (baseline world19): a UR5e hanging from a retractable ceiling gantry,
# four plants at (+-0.75, +-0.75) with 7 fruits each: 28 red fruits.
name: scenario2
plant_seed: 2
arm:
  mount: retractable
  mount_urdf: ur5e/retractable_mount.urdf
  # gantry (x, y, z_ext) = (-0.8, -0.2, 0), arm (0, 0, 0, pi/2, -pi/2, 0), the baseline's home
  home_joints: [-0.8, -0.2, 0.0, 0.0, 0.0, 0.0, 1.5707963267948966, -1.5707963267948966, 0.0]
camera:
  width: 640
  height: 480
  hfov_deg: 80.0
  min_range_m: 0.15
  max_range_m: 3.0
noise:
  gaussian: {enabled: true, relative_sigma: 0.003, absolute_sigma_m: 0.001}
  salt_pepper: {enabled: true, probability: 0.003, max_depth_m: 10.0}
  shadowing: {enabled: true, baseline_m: 0.05, projector_hfov_deg: 90.0}
  blur: {enabled: false, sigma_px: 0.5}
workspace:
  min_m: [-1.95, -1.65, 0.35]
  max_m: [1.75, 1.85, 2.45]
plants:
  - {name: capsicum_plant_6_0, template: capsicum_6, position_m: [0.75, 0.75, 0.031]}
  - {name: capsicum_plant_6_0_clone, template: capsicum_6, position_m: [0.75, -0.75, 0.031]}
  - {name: capsicum_plant_6_0_clone_0, template: capsicum_6, position_m: [-0.75, -0.75, 0.031]}
  - {name: capsicum_plant_6_0_clone_1, template: capsicum_6, position_m: [-0.75, 0.75, 0.031]}
