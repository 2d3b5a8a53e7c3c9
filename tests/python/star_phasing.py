"""Mesh phasing of seed 001's star train from the gear data alone (standard library only).

An independent implementation of the phases gearcm's `phasing` command prints for
datasets/systems/seed001-star.toml (see src/geometry/planetary.rs for the derivation):
transverse module and pressure angle from the normal data, the operating pressure angles of
the external and internal meshes, the planet's half tooth angle on each operating pitch
circle, the approach lengths (contact start to pitch point) and
gamma_rs = frac(z_p/2 - z_p (h_s + h_r)/2pi + (g_s - g_r)/p_bt).

Call: python3 tests/python/star_phasing.py   (prints one JSON object)
"""

import json
import math

M_N = 1.5  # mm, seed 001 Table 2.2
ALPHA_N = math.radians(25.0)
BETA = math.radians(31.9218)
Z_S, Z_P, Z_R = 44, 41, 126
X_S, X_P, X_R = 0.056, 0.2077, 0.47
HA = 1.0  # addendum coefficient (the gear files' choice)


def inv(a):
    return math.tan(a) - a


def inv_inverse(v):
    a = 0.5
    for _ in range(60):
        a -= (inv(a) - v) / math.tan(a) ** 2
    return a


m_t = M_N / math.cos(BETA)
alpha_t = math.atan(math.tan(ALPHA_N) / math.cos(BETA))
p_bt = math.pi * m_t * math.cos(alpha_t)
r_b = {z: m_t * z / 2 * math.cos(alpha_t) for z in (Z_S, Z_P, Z_R)}
# Operating pressure angles: external sun-planet, internal planet-ring (tooth counts and shifts
# of the ring negated).
aw_s = inv_inverse(inv(alpha_t) + 2 * math.tan(ALPHA_N) * (X_S + X_P) / (Z_S + Z_P))
aw_r = inv_inverse(inv(alpha_t) + 2 * math.tan(ALPHA_N) * (X_R - X_P) / (Z_R - Z_P))
a_s = m_t * (Z_S + Z_P) / 2 * math.cos(alpha_t) / math.cos(aw_s)
a_r = m_t * (Z_R - Z_P) / 2 * math.cos(alpha_t) / math.cos(aw_r)
# Tip radii (no tip shortening): external r + m (h_a + x), internal r - m (h_a - x).
r_ap = m_t * Z_P / 2 + M_N * (HA + X_P)
r_ar = m_t * Z_R / 2 - M_N * (HA - X_R)
# Approach: from where the driven gear's tip cuts the line of action to the pitch point.
g_s = r_b[Z_S] * math.tan(aw_s) - (a_s * math.sin(aw_s) - math.sqrt(r_ap**2 - r_b[Z_P] ** 2))
g_r = r_b[Z_P] * math.tan(aw_r) - (math.sqrt(r_ar**2 - r_b[Z_R] ** 2) - a_r * math.sin(aw_r))
half_base = math.pi / (2 * Z_P) + 2 * X_P * math.tan(ALPHA_N) / Z_P + inv(alpha_t)
h_s = half_base - inv(aw_s)
h_r = half_base - inv(aw_r)
value = Z_P / 2 - Z_P * (h_s + h_r) / (2 * math.pi) + (g_s - g_r) / p_bt
print(
    json.dumps(
        {
            "ring_to_sun": value - math.floor(value),
            "sun_mesh_approach_mm": g_s,
            "ring_mesh_approach_mm": g_r,
            "base_pitch_mm": p_bt,
            "sun_planet_centre_distance_mm": a_s,
            "planet_ring_centre_distance_mm": a_r,
        }
    )
)
