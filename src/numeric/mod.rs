//! The numeric core: pendulum periods, numerical integration, root finding.
