# The design study's fastest design at no more energy per metre than Table 1's fish: trial
# 124 of 200 (docs/design/trials.csv; python -m fishrl.design ... --fish).
# Under the study's gaits: 0.0910 body lengths/s, 188.5 deg/s,
# 5405 J/m. Everything else is Table 1's (mass, inertia, drag: see docs/beyond.md).
defaults:
  - paper
  - _self_
l1: 5.346051739240332
l2: 3.073471933419937
l3: 6.580476327339731
k_m: 2.1200389323300817
b_m: 0.5577475357177027
c_m: 0.0589406759256028
V_max: 24.29187485457917
