//! Numerical building blocks: quadrature, root finding, monotone interpolation, the ODE integrator.
pub mod interp;
pub mod ode;
pub mod quad;
pub mod root;
