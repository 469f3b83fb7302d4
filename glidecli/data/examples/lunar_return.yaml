# An Apollo-like capsule returning from the Moon (11 km/s): L/D 0.3, a 4.69 m nose radius, so
# the summary has the stagnation-point heating (Sutton-Graves, Earth's air) beside the loads and
# the dynamic pressure.  At -6.5 deg it dips into the atmosphere and, lift up all the way,
# skips back out on the spherical Earth: the closed form is Sec. 5.4's.
name: lunar_return
units: SI
planet: {model: both, radius: 6371000, g0: 9.80665}
atmosphere: {model: exponential, rho0: 1.225, scale_height: 7200}
vehicle: {mass: 5500, area: 12, cd: 1.3, lift_to_drag: 0.3, nose_radius: 4.69}
entry: {altitude: 122000, speed: 11000, flight_path_angle_deg: -6.5}
stop: {altitude: 0, time: 3600}
# glidecli montecarlo examples/lunar_return.yaml: the same entry under dispersions (each about
# the value above, in the file's units), 200 samples by default, the loads and the heat flux
# against limits.  glidecli simulate ignores these two blocks.
dispersions:
  entry.flight_path_angle_deg: {dist: truncnormal, sigma: 0.5, low: -8.0, high: -5.0}
  entry.speed: {dist: normal, sigma: 10}
  vehicle.mass: {dist: uniform, rel: 0.03}
  vehicle.lift_to_drag: {dist: normal, sigma_rel: 0.05}
  atmosphere.rho0: {dist: lognormal, sigma: 0.1}
montecarlo: {samples: 200, seed: 34, limits: {max_load: 12, max_heat_flux: 500}}
