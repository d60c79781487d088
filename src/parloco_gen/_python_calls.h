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

/* The inputs of a stance forward displacement that a program passes again and again, validated
 * once by the Python layer and kept (one per distinct mask, stance, foot distances and
 * tolerance), so that a call passes four arguments: see parloco_py_stance_fk. */
typedef struct {
    int n_legs;
    int legs[3];
    int sensed[9];
    int has_foot_distances;
    double foot_distances[3];
    double tolerance;
} parloco_py_fk_setup;

int parloco_py_stance_fk(const double *poe, const parloco_py_fk_setup *setup,
                         const unsigned char *joints, const unsigned char *world_feet, double *out);

void parloco_py_feet_in_base(size_t n, size_t n_legs, const double *poses, size_t pose_stride,
                             const double *feet, double *base_feet);

int parloco_py_robot_inverse_displacement(const double *leg_models, int n_legs, const double *pose,
                                          const double *feet, const double *reference,
                                          double *joints);

int parloco_py_stance_jacobians(const double *model, const double *joints, int n_legs, int leg_i,
                                int leg_j, int leg_k, double *J_x, double *J_q);

int parloco_py_stance_least_squares_pose(const double *poe, const double *joints, int n_legs,
                                         const int *legs, int k, const double *world_feet,
                                         double *out);

int parloco_py_active_mask(const unsigned char *active, int *mask);

int parloco_py_stance_conditioning(const double *model, const double *joints,
                                   const unsigned char *active, double tolerance, double *report);

int parloco_py_stance_body_twist(const double *model, const double *joints,
                                 const unsigned char *active, const double *joint_rates,
                                 double *out);

int parloco_py_leg_joint_torques(const double *poe, size_t n_legs, const double *joints,
                                 const double *forces, double *torques);

int parloco_py_leg_foot_forces(const double *poe, size_t n_legs, const double *joints,
                               const double *torques, double *forces);

int parloco_py_impass_inverse_kinematics_count(const double *geometry, int contact,
                                               double topology, int pair, double first,
                                               double second, double *out);
