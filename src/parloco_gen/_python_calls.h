/* Single-call entry points for the Python layer (src/parloco_gen/_python_calls.c): the
 * generated kernels with their outputs packed into one or two buffers, and small
 * inputs passed by value, so that a call from Python converts a few cffi arguments instead of
 * one per output (about 50 ns each). Declarations only: _build_ffi.py passes this file to
 * cffi's cdef as it is (no include guard, no #include). */

int parloco_py_leg_rprr_ik(const double *leg_model, double x, double y, double z, double *out);

int parloco_py_impass_inverse_kinematics(const double *geometry, int contact, double topology,
                                         int pair, double first, double second, double *doubles,
                                         int *ints);

int parloco_py_stance_forward_displacement(const double *poe, const double *joints, int n_legs,
                                           int leg_i, int leg_j, int leg_k, const int *sensed,
                                           const double *foot_distances,
                                           const double *world_feet, double tolerance, double *out);
