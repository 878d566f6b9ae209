"""Control: CasADi MPC for path tracking and docking, twist to wheel speeds, manipulator moves."""
