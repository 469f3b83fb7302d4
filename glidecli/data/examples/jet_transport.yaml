# The report's jet transport of Sec. 4.4 (W/S = 60 lb/ft^2, C_D = 0.015 + 0.042 C_L^2), english
# units.  The schema flies a constant C_L, so instead of the level deceleration of Eqs. (43)-(44)
# (which needs a varying C_L) this is the power-off glide at the C_L of E_max:
# C_L = sqrt(0.015/0.042) = 0.5976, C_D = 0.030, E = 19.9, from 40,000 ft on the equilibrium
# glide of Sec. 5.1 in the report's exponential atmosphere (lambda = 23,200 ft): the speed of
# Eq. (49), K_L u^2 sigma = 1 (688.3 ft/s, u = 0.797), and the inclination of Eq. (50),
# gamma = -(1/E) 2/(2 + u^2) = -2.1834 deg.  So the flat Earth glides without a phugoid (its
# load factor within 0.18% of sqrt(1 + E^2)/E down to the ground; an entry at -1/E = -2.88 deg
# swings by 1.8%); the spherical Earth's lighter gravity at altitude starts a small one (1%).
name: jet_transport
units: english
planet: {model: both, radius: 20902231, g0: 32.174}
atmosphere: {model: exponential, rho0: 0.0023769, scale_height: 23200}
vehicle: {wing_loading: 60, cd: 0.030, cl: 0.5976}
entry: {altitude: 40000, speed: 688.3, flight_path_angle_deg: -2.1834}
stop: {altitude: 0}
