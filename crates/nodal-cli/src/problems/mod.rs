//! One module per `case.problem`.

pub mod cloud;
