# glidecli figure spec: every number that shapes a figure of Miele (1960).
# Defaults follow ../shared/FIGURES.md.  Each figure entry holds:
#   caption, section, equations   what `glidecli list` shows, and the plot title
#   family    the parameter that labels each curve, with its values
#   grid      the variable along the curve: {start, stop, n, spacing: linear|log}
#   params    fixed parameters of the figure
#   plot      xlabel, ylabel, y2label, xscale, yscale, y2scale, xlim, ylim, y2lim, legend_title,
#             legend_loc, invert_x
#   validation  inputs for `glidecli verify` (the full equations of motion need them)
#   notes     free text shown in the report
constants:
  g_ft_s2: 32.174        # acceleration of gravity
  lambda_ft: 23200       # exponential atmosphere: sigma = exp(-h / lambda) (Sec. 5)

figures:
  1:
    caption: Relationship between velocity and path inclination (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: Eq. (34); minimum-speed locus u = sqrt(-sin gamma); terminal speed u = 1
    family: {C: [-2, -1, 0, 0.25, 1, 4]}
    grid:
      gamma_deg: {start: -90, n: 400}     # stop: where u reaches u_clip (before the asymptote)
    params: {u_clip: 3}
    validation: {reference_speed_ft_s: 300}   # V_R of Eq. (29): the density then varies over eta
    plot: {xlabel: "path inclination γ (deg)", ylabel: "velocity u", xlim: [-90, 90], ylim: [0, 3]}
    notes: Each curve runs from the vertical dive (u -> 1) up to its asymptote gamma_a(C), cut at u = 3.

  2:
    caption: Asymptotic value of the path inclination (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: C = sin(γa)/cos²(γa) + ln tan(π/4 + γa/2)
    grid:
      C: {start: -5, stop: 10, n: 301}
    plot: {xlabel: "integration constant C", ylabel: "asymptotic inclination γa (deg)"}

  3:
    caption: Geometry of the flight path (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: Eqs. (34)-(35), horizontal launch, C = 1/u1²
    family: {u1: [0.5, 1, 2]}
    grid:
      gamma_deg: {start: 0, n: 400}       # stop: where eta reaches eta_cut
    params: {eta_cut: -3}
    validation: {reference_speed_ft_s: 300}
    plot: {xlabel: "horizontal distance ξ", ylabel: "altitude η", ylim: [-3, 0]}

  4:
    caption: Limiting distance traveled by an object launched horizontally (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: "ξlim = ∫ u² dγ from -π/2 to 0, Eqs. (34)-(35)"
    grid:
      u1: {start: 0.01, stop: 5, n: 400}
    validation: {reference_speed_ft_s: 300}
    plot: {xlabel: "initial velocity u1", ylabel: "limiting distance ξlim", xlim: [0, 5]}

  5:
    caption: The functions A(u) and B(u).
    section: "4.4"
    equations: Eqs. (41)-(42), continuous arctangent branch
    grid:
      u: {start: 0, stop: 3, n: 301}
    plot: {xlabel: "velocity u", ylabel: "A, B"}

  6:
    caption: Level flight deceleration distance and deceleration time of a typical jet transport at different altitudes.
    section: "4.4"
    equations: Eqs. (43)-(44); 1959 ARDC standard atmosphere
    grid:
      h_ft: {start: 0, stop: 40000, n: 401}
    params:
      wing_loading_lb_ft2: 60
      CD0: 0.015
      K: 0.042
      V1_ft_s: 750
      V2_ft_s: 300
    plot: {xlabel: "altitude h (ft, geopotential)", ylabel: "distance X (statute miles)", y2label: "time t (s)"}
    notes: The report says about 15 miles at sea level and about 24 miles at 30,000 ft.

  7:
    caption: Relationship between flight altitude, instantaneous velocity, and lift factor for a shallow path.
    section: "5.1"
    equations: Eq. (49), η = ln K_L + 2 ln u (shallow path, Eqs. 48)
    family: {K_L: [5, 10, 20, 50, 100, 200]}
    grid:
      u: {start: 0.1, stop: 1, n: 201}      # each curve starts where eta = eta_min if that is above 0.1
    params: {eta_min: 0}                    # the ground: curves only where eta >= eta_min
    validation: {E: 10, u_start: 1}         # the full Eqs. (45) run from the shallow path at u_start
    plot: {xlabel: "velocity u", ylabel: "altitude η", xlim: [0, 1], legend_loc: upper left}
    notes: Low subsonic regime; each curve starts at the grid start or where it reaches the ground (u = 1/sqrt(K_L)).

  8:
    caption: Relationship between path inclination, instantaneous velocity, and lift to drag ratio for a shallow path.
    section: "5.1"
    equations: Eq. (50), γ = -(1/E) 2/(2 + u²)
    family: {E: [5, 10, 15, 20, 30, 40]}
    grid:
      u: {start: 0, stop: 1, n: 201}
    validation: {K_L: 100, u_start: 1}      # the full Eqs. (45) run ends at the ground, u = 1/sqrt(K_L)
    plot: {xlabel: "velocity u", ylabel: "path inclination γ (deg)", xlim: [0, 1], legend_loc: lower left}

  9:
    caption: The functions α(u) and β(u).
    section: "5.1"
    equations: "Eqs. (51)-(52): α = -(2 ln u + u²/2), β = 2/u - u"
    grid:
      u: {start: 0.1, stop: 1.5, n: 281}
    validation: {K_L: 200, E: 10, u_start: 1.5}
    plot: {xlabel: "velocity u", ylabel: "α, β", xlim: [0, 1.5]}
    notes: The caption's "e(u)" is alpha(u).

  10:
    caption: Peak altitude reached by a sounding rocket versus initial velocity and drag factor.
    section: "5.2"
    equations: corrected Eq. (61), E1(π2) = E1(π1) + (u1²/2) exp(-π1), η2 = ln(2 K_D / π2), solved exactly
    family: {K_D: [0, 0.01, 0.1, 1]}
    grid:
      u1: {start: 0, stop: 10, n: 401}
    params: {eta1: 0}
    validation: {n_points: 21}              # u1 values at which Eqs. (57) and (45) are integrated
    plot: {xlabel: "initial velocity u1", ylabel: "peak altitude η2", xlim: [0, 10], ylim: [0, 50], legend_loc: upper left}
    notes: K_D = 0 is flight in a vacuum, η2 = u1²/2. The report says about 80% of the vacuum peak for K_D = 0.1 and about 15% for K_D = 1.

  11:
    caption: Peak altitude reached by a sounding rocket versus initial velocity and initial altitude.
    section: "5.2"
    equations: corrected Eq. (61), solved exactly; η2 is the absolute peak altitude
    family: {eta1: [0, 1, 2, 4]}
    grid:
      u1: {start: 0, stop: 10, n: 401}
    params: {K_D: 0.1}
    validation: {n_points: 21}
    plot: {xlabel: "initial velocity u1", ylabel: "peak altitude η2", xlim: [0, 10], legend_title: "η1", legend_loc: upper left}
    notes: Dotted, flight in a vacuum from the same initial altitude, η2 = η1 + u1²/2.
