//! The control mathematics: switching curves and region, decision rules, laws, the oracle.
pub mod adaptive;
pub mod chain;
pub mod controller;
pub mod curves;
pub mod decision;
pub mod family;
pub mod geometry;
pub mod inputs;
pub mod lagged;
pub mod law;
pub mod load;
pub mod model;
pub mod openloop;
pub mod oracle;
pub mod pair;
pub mod posterior;
pub mod region;
