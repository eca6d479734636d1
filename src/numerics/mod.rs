//! Numerical building blocks: quadrature, root finding, the ODE integrator.
pub mod ode;
pub mod quad;
pub mod root;
