# glidecli figure spec: every number that shapes a figure of Miele (1960).
# The families and ranges are the project's defaults (docs/CSV.md says what each CSV column
# holds).  Each figure entry holds:
#   caption, section, equations   what `glidecli list` shows, and the plot title
#   family    the parameter that labels each curve, with its values
#   grid      the variable along the curve: {start, stop, n, spacing: linear|log}
#   params    fixed parameters of the figure (everything its picture and table are drawn from,
#             e.g. the entry speed a scale in g or a note states)
#   plot      xlabel, ylabel, y2label, xscale, yscale, y2scale, xlim, ylim, y2lim, legend_title,
#             legend_loc (inside the axes; default: the legend sits outside, on the right),
#             invert_x, note (one line under the axes: normalisation, reference speed);
#             texts may use matplotlib mathtext ($K_B$, $\gamma_1$)
#   validation  inputs of `glidecli verify` and --overlay alone (the full equations of motion
#             need them; `glidecli fig` neither reads nor checks them)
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
    params: {u_clip: 3, reference_speed_ft_s: 300}   # V_R of Eq. (29): the density then varies over eta
    plot: {xlabel: 'path inclination $\gamma$ (deg)', ylabel: 'velocity $u = V/V_R$', xlim: [-90, 90], ylim: [0, 3]}
    notes: Each curve runs from the vertical dive (u -> 1) up to its asymptote gamma_a(C), cut at u = 3.

  2:
    caption: Asymptotic value of the path inclination (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: C = sin(γa)/cos²(γa) + ln tan(π/4 + γa/2)
    grid:
      C: {start: -5, stop: 10, n: 301}
    plot: {xlabel: 'integration constant $C$', ylabel: 'asymptotic inclination $\gamma_a$ (deg)'}

  3:
    caption: Geometry of the flight path (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: Eqs. (34)-(35), horizontal launch, C = 1/u1²
    family: {u1: [0.5, 1, 2]}
    grid:
      gamma_deg: {start: 0, n: 400}       # stop: where eta reaches eta_cut
    params: {eta_cut: -3, reference_speed_ft_s: 300}
    # drawn with equal scales (xi and eta share the unit V_R^2/g): the x limits follow the axes' shape
    plot: {xlabel: 'horizontal distance $\xi = Xg/V_R^2$', ylabel: 'altitude $\eta = hg/V_R^2$', ylim: [-3.1, 0.1]}

  4:
    caption: Limiting distance traveled by an object launched horizontally (zero lift, homogeneous atmosphere).
    section: "4.2"
    equations: "ξlim = ∫ u² dγ from -π/2 to 0, Eqs. (34)-(35)"
    grid:
      u1: {start: 0.01, stop: 5, n: 400}
    params: {reference_speed_ft_s: 300}
    plot: {xlabel: 'initial velocity $u_1 = V_1/V_R$', ylabel: 'limiting distance $\xi_\mathrm{lim}$', xlim: [0, 5]}

  5:
    caption: The functions A(u) and B(u).
    section: "4.4"
    equations: Eqs. (41)-(42), continuous arctangent branch
    grid:
      u: {start: 0, stop: 3, n: 301}
    plot: {xlabel: 'velocity $u = V/V_R$', ylabel: '$A$, $B$'}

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
      CL_max: 1.5            # a transport's maximum lift coefficient (clean): shaded above it at V2
    plot: {xlabel: 'altitude $h$ (ft, geopotential)', ylabel: 'distance $X_2 - X_1$ (statute miles)', y2label: 'time $t_2 - t_1$ (s)', ylim: [0, 30], y2lim: [0, 280]}
    notes: The report says about 15 miles at sea level and about 24 miles at 30,000 ft.

  7:
    caption: Relationship between flight altitude, instantaneous velocity, and lift factor for a shallow path.
    section: "5.1"
    equations: Eq. (49), η = ln K_L + 2 ln u (shallow path, Eq. (48))
    family: {K_L: [5, 10, 20, 50, 100, 200]}
    grid:
      u: {start: 0.07, stop: 1, n: 201}     # each curve starts where eta = eta_min (K_L = 200: u = 0.0707)
    params: {eta_min: 0}                    # the ground: curves only where eta >= eta_min
    validation: {E: 10, u_start: 1}         # the full Eqs. (45) run from the shallow path at u_start
    plot: {xlabel: 'velocity $u = V/\sqrt{\lambda g}$', ylabel: 'altitude $\eta = h/\lambda$, Eq. (49)', xlim: [0, 1]}
    notes: Low subsonic regime; each curve starts where it reaches the ground (u = 1/sqrt(K_L)).

  8:
    caption: Relationship between path inclination, instantaneous velocity, and lift to drag ratio for a shallow path.
    section: "5.1"
    equations: Eq. (50), γ = -(1/E) 2/(2 + u²)
    family: {E: [5, 10, 15, 20, 30, 40]}
    grid:
      u: {start: 0, stop: 1, n: 201}
    validation: {K_L: 100, u_start: 1}      # the full Eqs. (45) run ends at the ground, u = 1/sqrt(K_L)
    plot: {xlabel: 'velocity $u = V/\sqrt{\lambda g}$', ylabel: 'path inclination $\gamma$ (deg, Eq. (50))', xlim: [0, 1]}

  9:
    caption: The functions α(u) and β(u).
    section: "5.1"
    equations: "Eqs. (51)-(52): α = -(2 ln u + u²/2), β = 2/u - u"
    grid:
      u: {start: 0.1, stop: 1.5, n: 281}
    validation: {K_L: 200, E: 10, u_start: 1.5}
    plot: {xlabel: 'velocity $u = V/\sqrt{\lambda g}$', ylabel: '$\alpha(u)$, $\beta(u)$', xlim: [0, 1.5]}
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
    plot: {xlabel: 'initial velocity $u_1 = V_1/\sqrt{\lambda g}$', ylabel: 'peak altitude $\eta_2 = h_2/\lambda$', xlim: [0, 10], ylim: [0, 52]}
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
    plot: {xlabel: 'initial velocity $u_1 = V_1/\sqrt{\lambda g}$', ylabel: 'peak altitude $\eta_2 = h_2/\lambda$', xlim: [0, 10], legend_title: '$\eta_1$'}
    notes: The inset gives the climb as a fraction of the climb in a vacuum, (η2 - η1)/(u1²/2) (CSV column climb_over_vacuum); the vacuum is its dotted line 1. The vacuum peaks η1 + u1²/2 are the CSV column eta2_vacuum.

  12:
    caption: Velocity distribution along a re-entry path.
    section: "5.3"
    equations: Eq. (69), heavy body (solid); Eq. (80), light body (dotted)
    family: {C: [100]}
    grid:
      pi: {start: 1.0e-4, stop: 10, n: 401, spacing: log}
    validation: {K_B: 10, eta1: 12, gamma1_deg: -30}   # entry for verify: h1 = 278,400 ft
    plot: {xlabel: "$\\pi = K_B\\,\\sigma$", ylabel: "$u/\\sqrt{2C}$", xscale: log, xlim: [1.0e-4, 10], ylim: [0, 1.1]}
    notes: C = 100 is the report's intermediate-range missile.

  13:
    caption: Velocity distribution along a re-entry path.
    section: "5.3"
    equations: Eq. (69), heavy body (solid); Eq. (80), light body (dotted)
    family: {C: [300]}
    grid:
      pi: {start: 1.0e-4, stop: 10, n: 401, spacing: log}
    validation: {K_B: 10, eta1: 12, gamma1_deg: -30}
    plot: {xlabel: "$\\pi = K_B\\,\\sigma$", ylabel: "$u/\\sqrt{2C}$", xscale: log, xlim: [1.0e-4, 10], ylim: [0, 1.1]}
    notes: C = 300 is the report's long-range missile.

  14:
    caption: Maximum velocity point in a re-entry path.
    section: "5.3"
    equations: root of Eq. (70), C = exp(π)/π − Ei(π)
    grid:
      C: {start: 10, stop: 1000, n: 401, spacing: log}
    validation:
      C: {start: 10, stop: 1000, n: 9, spacing: log}
      K_B: 10
      eta1: 12
      gamma1_deg: -30
    plot: {xlabel: "integration constant $C$", ylabel: "$\\pi$ at the velocity maximum (root of Eq. (70))", xscale: log, yscale: log, xlim: [10, 1000]}

  15:
    caption: Maximum velocity in a re-entry path.
    section: "5.3"
    equations: Eq. (71), u_max = √(2/π) at the root of Eq. (70)
    grid:
      C: {start: 10, stop: 1000, n: 401, spacing: log}
    validation:
      C: {start: 10, stop: 1000, n: 9, spacing: log}
      K_B: 10
      eta1: 12
      gamma1_deg: -30
    plot: {xlabel: "integration constant $C$", ylabel: "$u_{\\max}/\\sqrt{2C}$, Eq. (71)", xscale: log, xlim: [10, 1000]}

  16:
    caption: Distribution of decelerations along a re-entry path.
    section: "5.3"
    equations: Eq. (73), heavy body (solid); Eq. (82), light body (dotted)
    family: {C: [100, 300]}
    grid:
      pi: {start: 1.0e-3, stop: 10, n: 401, spacing: log}
    validation: {K_B: 10, eta1: 12, gamma1_deg: -30}
    plot: {xlabel: "$\\pi = K_B\\,\\sigma$", ylabel: "$\\alpha/C$", xscale: log, xlim: [1.0e-3, 10]}
    notes: α = (dV/dt)/(g sin γ), the deceleration in g per |sin γ|, Eq. (72).

  17:
    caption: Maximum deceleration point in a re-entry path.
    section: "5.3"
    equations: root π > 1 of Eq. (74), C = exp(π)/(π − 1) − Ei(π)
    grid:
      C: {start: 10, stop: 1000, n: 401, spacing: log}
    validation:
      C: {start: 10, stop: 1000, n: 9, spacing: log}
      K_B: 10
      eta1: 12
      gamma1_deg: -30
    plot: {xlabel: "integration constant $C$", ylabel: "$\\pi$ at the deceleration maximum (root $\\pi > 1$ of Eq. (74))", xscale: log, xlim: [10, 1000]}

  18:
    caption: Maximum deceleration in a re-entry path.
    section: "5.3"
    equations: Eq. (75), α_max = 1/(π − 1) at the root of Eq. (74)
    grid:
      C: {start: 10, stop: 1000, n: 401, spacing: log}
    validation:
      C: {start: 10, stop: 1000, n: 9, spacing: log}
      K_B: 10
      eta1: 12
      gamma1_deg: -30
    plot: {xlabel: "integration constant $C$", ylabel: "maximum deceleration $\\alpha_{\\max}$, Eq. (75)", xscale: log, yscale: log, xlim: [10, 1000]}

  19:
    caption: Envelope of the largest decelerations occurring in a re-entry path.
    section: "5.3"
    equations: Eqs. (74)-(77); boundary α = 1/(K_B − 1) (dot-dash); light body Eqs. (84)-(85) (dotted)
    family: {C: [30, 100, 300, 1000]}
    grid:
      K_B: {start: 0.05, stop: 50, n: 401, spacing: log}
    validation: {eta1: 12, gamma1_deg: -30, K_B_stride: 16}
    plot: {xlabel: "ballistic factor $K_B$", ylabel: "largest deceleration $\\alpha$", xscale: log, yscale: log, xlim: [0.05, 50], ylim: [0.1, 1000]}
    notes: Right of the dot-dash line the largest deceleration is an analytical maximum above sea level; left of it, the sea-level value.

  20:
    caption: Velocity-altitude diagram along a re-entry path for several values of the ballistic factor (light body approximation).
    section: "5.3.1"
    equations: Eq. (81)
    family: {K_B: [0.01, 0.1, 1, 10, 100]}
    grid:
      eta: {start: 0, stop: 10, n: 401}
    params: {u1: 22}                    # entry speed u1 = V1/sqrt(lambda g): V1 = 19,000 ft/s
    validation: {eta1: 12, gamma1_deg: -30}
    plot: {xlabel: "$u/\\sqrt{2C}$, Eq. (81)", ylabel: "altitude $\\eta = h/\\lambda$", xlim: [-0.02, 1.05], ylim: [0, 10]}
    notes: The report - K_B < 0.1 loses less than 5% of the velocity.

  21:
    caption: Deceleration-altitude diagram along a re-entry path for several values of the ballistic factor (light body approximation).
    section: "5.3.1"
    equations: Eq. (83)
    family: {K_B: [0.01, 0.1, 1, 10, 100]}
    grid:
      eta: {start: 0, stop: 10, n: 401}
    params: {u1: 22}
    validation: {eta1: 12, gamma1_deg: -30}
    plot: {xlabel: "$\\alpha/C$, Eq. (83)", ylabel: "altitude $\\eta = h/\\lambda$", xscale: log, xlim: [1.0e-7, 1], ylim: [0, 10]}

  22:
    caption: Effect of the entrance angle on the geometry of a skipping path.
    section: "5.4"
    equations: Eq. (91) altitude, Eq. (94) range (report), Eq. (93) exact range (xi_exact); C = K_L sigma1 - cos gamma1
    family: {gamma1_deg: [-5, -10, -20, -30]}
    grid:
      gamma_over_gamma1: {start: 1, stop: -1, n: 401}   # gamma runs from gamma1 (entry) to -gamma1 (exit)
    params: {eta1: 10, K_L: 1}
    validation: {V1_ft_s: 26000, E: 1}   # full Eqs. (45): near-circular entry speed (u1 = 30), L/D = 1
    plot: {xlabel: 'horizontal distance $\xi = X/\lambda$, Eq. (94)', ylabel: 'altitude $\eta = h/\lambda$, Eq. (91)', ylim: [0, 10.5]}
    notes: >-
      Gravity neglected, Eqs. (87)–(88); the path leaves at eta1 with gamma2 = -gamma1 and its lowest
      point (gamma = 0) is eta = ln(K_L/(1 + C)). xi is Eq. (94), the report's expansion in
      phi = K_L sigma1/sin^2 gamma1; the exact range of Eq. (93) is given beside it in the data
      (xi_exact). Every path clears the ground (K_L > 1 + C).

  23:
    caption: Effect of the lift factor on the geometry of a skipping path.
    section: "5.4"
    equations: Eq. (91) altitude, Eq. (94) range (report), Eq. (93) exact range (xi_exact); C = K_L sigma1 - cos gamma1
    family: {K_L: [0.1, 0.3, 1, 3, 10]}
    grid:
      gamma_over_gamma1: {start: 1, stop: -1, n: 401}   # gamma runs from gamma1 (entry) to -gamma1 (exit)
    params: {eta1: 10, gamma1_deg: -20}
    validation: {V1_ft_s: 26000, E: 1}
    plot: {xlabel: 'horizontal distance $\xi = X/\lambda$, Eq. (94)', ylabel: 'altitude $\eta = h/\lambda$, Eq. (91)', ylim: [0, 10.5]}
    notes: >-
      As Fig. 22 at gamma1 = -20 deg. The ground limit at this entrance angle is K_L > 0.0603
      (K_L (1 - sigma1) > 1 - cos gamma1); K_L = 0.1 dips to eta = 0.51.

  24:
    caption: Effect of the entrance angle and the lift factor on the overall range flown during the skipping phase.
    section: "5.4"
    equations: Eq. (95) total range (report); Eq. (94) at the exit (xi_total_eq94); Eq. (93) exact (xi_total_exact)
    family: {K_L: [0.1, 1, 10]}
    grid:
      gamma1_deg: {start: -3, stop: -40, n: 400}   # a curve stops earlier where its path would reach the ground
    params: {eta1: 10}
    validation: {V1_ft_s: 26000, E: 1, gamma1_deg: [-3, -5, -10, -20, -30, -40], overlay_n: 38}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: 'overall range $\xi_2 = X_2/\lambda$', yscale: log, xlim: [0, 40]}
    notes: >-
      Ground clearance: the path's lowest point is eta_low = ln(K_L/(1 + C)) with C = K_L sigma1 -
      cos gamma1, so it stays above the ground only while K_L (1 - sigma1) > 1 - cos gamma1. A
      curve whose path would reach the ground stops there: its grid ends at the grazing entrance
      angle (eta_low = 0, the last row; K_L = 0.1 ends at gamma1 = -25.84 deg), it has no rows
      beyond. The plot shows |gamma1|, the CSV keeps the sign. Eq. (95) drops ln(1 + phi/2) from
      Eq. (94) and both expand in phi = K_L sigma1/sin^2 gamma1 (phi = 0.17 at K_L = 10, 3 deg).

  25:
    caption: Maximum acceleration point in a skipping path.
    section: "5.4"
    equations: "Eq. (99), root in (γ1, 0): tan(γ*/2) = -a(1+C)/(1 + sqrt(1 + a²(1-C²))), a = 2/E, C = -cos γ1"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}   # eta1, K_L: only for the *_exact columns (K_L sigma1 kept); V1: the scale in g
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: 'inclination of the maximum load $|\gamma^*|$ (deg)', xlim: [0, 40], ylim: [0, 40]}
    notes: >-
      The report's normalisation (K_L sigma1 dropped, Eq. (99) as printed): gamma* depends on gamma1
      and E alone; the data's gamma_star_exact_deg keeps K_L sigma1 (eta1 = 10, K_L = 1). gamma*
      lies in (gamma1, 0): the maximum is on the descending branch. The plot shows magnitudes.

  26:
    caption: Maximum normal acceleration in a skipping path.
    section: "5.4"
    equations: "corrected Eq. (98) at γ*: αn,max/u1² = -(E/2) sin γ* exp(2(γ1 - γ*)/E)"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{n,\max}/u_1^2$', xlim: [0, 40]}
    notes: &accnotes >-
      Divided by u1^2 (the report's Eqs. (98) and (100) with u1^2 for u1, see the errata) and with
      K_L sigma1 dropped, as in the report: the plotted quantity depends on gamma1 and E alone. The
      data's exact columns keep K_L sigma1 = K_L exp(-eta1) (eta1 = 10, K_L = 1); its columns in g
      are those times u1^2 for V1 = 26,000 ft/s (u = V/sqrt(lambda g)). alpha_t = alpha_n/E,
      alpha = alpha_n sqrt(1+E^2)/E.

  27:
    caption: Maximum tangential deceleration in a skipping path.
    section: "5.4"
    equations: "αt,max = αn,max / E"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{t,\max}/u_1^2$', xlim: [0, 40]}
    notes: *accnotes

  28:
    caption: Maximum total acceleration in a skipping path.
    section: "5.4"
    equations: "αmax = αn,max sqrt(1 + E²) / E"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, inset_gamma1_deg: -20, V1_ft_s: 26000}   # inset: alpha_max/u1^2 against E at this angle
    validation:
      gamma1_deg: [-40, -30, -20, -10, -5]
      eta1_far: 40
      overlay_n: 30
      entry_speeds_ft_s: [20000, 26000]   # "20-30 g": ICBM-class and near-circular entry speeds
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{\max}/u_1^2$', xlim: [0, 40]}
    notes: *accnotes

  29:
    caption: Normal acceleration at the lowest point of a skipping path.
    section: "5.4"
    equations: "corrected Eq. (100): αn,low/u1² = (1 - cos γ1) exp(2γ1/E)"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{n,\mathrm{low}}/u_1^2$', xlim: [0, 40]}
    notes: *accnotes

  30:
    caption: Tangential deceleration at the lowest point of a skipping path.
    section: "5.4"
    equations: "αt,low = αn,low / E, corrected Eq. (100)"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{t,\mathrm{low}}/u_1^2$', xlim: [0, 40]}
    notes: *accnotes

  31:
    caption: Total acceleration at the lowest point of a skipping path.
    section: "5.4"
    equations: "αlow = αn,low sqrt(1 + E²) / E, corrected Eq. (100)"
    family: {E: [0.5, 1, 2, 4]}
    grid:
      gamma1_deg: {start: -40, stop: -0.1, n: 400}
    params: {eta1: 10, K_L: 1, V1_ft_s: 26000}
    validation: {gamma1_deg: [-40, -30, -20, -10, -5], eta1_far: 40, overlay_n: 30}
    plot: {xlabel: 'entrance angle $|\gamma_1|$ (deg)', ylabel: '$\alpha_{\mathrm{low}}/u_1^2$', xlim: [0, 40]}
    notes: "The caption of Fig. 31 is not legible in the report; the one here says what is plotted. Divided by u1^2 with K_L sigma1 dropped, as Figs. 26-30; the data's exact columns keep K_L sigma1, its columns in g are those times u1^2 for V1 = 26,000 ft/s."
