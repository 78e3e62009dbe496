# The paper's values and figure statements (/work/shared/paper.txt) that no other file of the suite
# holds, for `scoria report` (read by analysis/scoria/paper.py). Each value is written once:
#   - the measurements and the paper's own DEM results the model-error loop compares with
#     (angle of repose 31 deg, Gs, Table 2 n and N_c, the mean pore sizes of section 4.4, the
#     sieve curves) are in params/measurements/paper.yaml;
#   - Table 1 (Dmin, Dmax, Cu, Cc) is the model's GSD input, params/samples/sample{1,2}.yaml `gsd`;
#   - the paper's (mu_f, mu_r) choice is scoria.calibrate.PAPER_CHOICE.
# `source` cites the paper's table, section or figure; `note` says how we read a value.
format_version: 1
samples:
  sample1:
    n_spheres:
      value: 70000
      units: "1"
      source: "section 4: 'The specimen, with a Cu=2.98, required 70,000 particles'"
    expected_grains_per_area:
      value: 6.93e+4
      units: "1/m^2"
      source: "section 4.2 (Figure 11): 'The expected value of particles per unit of area in sample 1 is 6.93x10^4'"
      note: "the paper prints no units; read as grains per square metre (our N_V mean(D) is 1/m^2)"
  sample2:
    n_spheres:
      value: 90000
      units: "1"
      source: "section 4: 'sample with a Cu=5.21 required 90,000 particles'"
    expected_grains_per_area:
      value: 2.05e+5
      units: "1/m^2"
      source: "section 4.2 (Figure 11): '... and in sample 2 is 2.05x10^5'"
      note: "the paper prints no units; read as grains per square metre"
specimen:
  edge_m:
    value: 0.30
    units: m
    source: "section 4: 'The dimensions of each specimen were 30 cm in height and 30 cm in width'"
  reduction:
    value: "none stated"
    source: "section 4 gives the sphere counts only; the truncation of the fines that matches them is our reading (README 'Profiles')"
  cmc_edge_over_dmax:
    value: 12
    units: "1"
    source: "section 4.1: 'The porosity of specimens was estimated using a cmc with a=12Dmax'"
  monte_carlo_points:
    value: 1.0e+7
    units: "1"
    source: "section 4.1: '10^7 or more random points' (Auvinet & Sanchez 2023)"
  border_margin_over_dmin:
    value: 2
    units: "1"
    source: "section 4.1: 'a distance equal to l=2Dmin between the specimen borders and cmc'"
  sigma_n_negligible_above_over_dmax:
    value: 10
    units: "1"
    source: "section 4.1 (Figure 10): 'the effect of cmc size is negligible for cube edge lengths greater than 10Dmax'"
repose:
  sweep_mu_f:
    value: [0.4, 0.8]
    units: "1"
    source: "section 3: 'values of mu_f and mu_r ranging from 0.4 to 0.8 and 0.1 to 0.9, respectively'"
  sweep_mu_r:
    value: [0.1, 0.9]
    units: "1"
    source: "section 3 (as sweep_mu_f)"
gamma_alpha_isotropic:
  value: 0.5
  units: "1"
  source: "section 4.3: 'Gamma(alpha, beta)=1/4 and Gamma(alpha)=1/2' for geometric isotropy"
# What the paper says each figure shows (its figures are not in the text we have).
figures:
  fig1: "Figure 1: the two sieve curves (sample 1 natural, sample 2 hypothetical subbase)."
  fig6: "Figure 6: the cones formed for the combinations of mu_f in 0.4-0.8 and mu_r in 0.1-0.9."
  fig7: >-
    Figure 7: AR against mu_f and mu_r; 'the value of AR is proportional to mu_r'; mu_f = 0.7 and
    mu_r = 0.6 adopted (section 3), matching the measured angle.
  fig8: "Figure 8: numerical against experimental GSD, 'a good fit is observed in both cases'."
  fig9: "Figure 9: porosity against cmc size for both samples: 'as a increases, porosity converges toward a stable value'."
  fig10: "Figure 10: sigma_n against cmc size: negligible effect of the cmc size beyond 10 Dmax."
  fig11: >-
    Figure 11: grains intercepted per unit area against height / Dmin: 'a higher grain concentration
    near the bottom' (segregation), more pronounced in sample 2; sample 1 'nearly constant'.
  fig13: >-
    Figure 13: Gamma(alpha) of both samples: 'a high concentration of contacts near the poles'
    (inherent anisotropy); 'no effect of grain size distribution on Gamma(alpha)'.
  fig14: >-
    Figure 14: F3V(p) of both specimens; 'sample 1 exhibits a more uniform F3V(p) distribution'; the
    mean pore sizes are the section 4.4 values.
  table2: "Table 2: n and N_c of the two specimens (cmc of 12 Dmax); 'both samples exhibit similar porosity values', sample 2 the higher N_c."
