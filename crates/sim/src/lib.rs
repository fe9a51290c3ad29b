//! Closed-loop simulation of optimal trajectory tracking: scenario, nominal trajectory,
//! linearization, sweep, gain schedule, closed loop and outputs.
