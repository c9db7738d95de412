//! Electrostatics unit (physics.md sec. 2): `div(eps0 eps_m grad phi) = -q_v`,
//! `E = -grad phi`, `F_es,s = q_s a_s E`.
