// Relative viscosity eta / eta_s of dilute suspensions of rigid particles in a
// Newtonian solvent (Stokes flow, no Brownian motion, no inertia).
// Each needs 0 <= phi < 1 (std::invalid_argument otherwise) and returns the
// formula's value anywhere in that range: staying inside the validity stated
// below is the caller's business (see docs/reference.md).
#pragma once

namespace slurry::reference {

// Einstein (1906/1911), 3D spheres: 1 + 2.5 phi. First order in phi, no
// hydrodynamic interactions: the neglected pair term (6.2 phi^2 in
// Batchelor's law) reaches 1% of eta at phi ~ 0.04.
double einstein(double phi);

// Batchelor (1977), 3D hard spheres in pure straining flow, including the
// pair interactions: 1 + 2.5 phi + 6.2 phi^2. The paper uses it for
// phi < ~0.1 (paper section 3.2); the O(phi^3) terms are not known exactly.
double batchelor(double phi);

// 2D analogue for disks (rigid circular cylinders in a plane flow), area
// fraction phi: 1 + 2 phi (dilute limit; coefficient 2 instead of 2.5,
// e.g. Brady 1983). Dilute only (phi below ~0.05); Batchelor's law is a 3D
// check and must not be used for a 2D simulation.
double einstein_2d(double phi);

}  // namespace slurry::reference
