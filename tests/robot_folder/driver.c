/* Drives a robot's own C folder (derive/robot_folder.py) from standard input, for
 * tests/test_robot_folder.py: compiled with -DROBOT_HEADER='"parloco_NAME.h"' and
 * -DROBOT=NAME. Each input line is a command; each output line the numbers it produced.
 *   fk LEG q1 q2 q3         -> status foot(3) jacobian(9)
 *   ik LEG x y z            -> status joints(12) residual(4) branch_status(4) within(4)
 *   torques q(3L) f(3L)     -> status torques(3L)
 */
#include <stdio.h>
#include <string.h>

#include ROBOT_HEADER

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define CALL(suffix) CAT(CAT(parloco_, ROBOT), suffix)
#define LEGS CAT(CAT(PARLOCO_, ROBOT_UPPER), _LEGS)

int main(void)
{
    char command[16];
    while (scanf("%15s", command) == 1) {
        if (strcmp(command, "fk") == 0) {
            int leg, status, k;
            double q[3], foot[3], jacobian[9];
            if (scanf("%d %lf %lf %lf", &leg, &q[0], &q[1], &q[2]) != 4) return 1;
            status = CALL(_leg_fk)(leg, q, foot);
            (void)CALL(_foot_jacobian)(leg, q, jacobian);
            printf("%d", status);
            for (k = 0; k < 3; ++k) printf(" %.17g", foot[k]);
            for (k = 0; k < 9; ++k) printf(" %.17g", jacobian[k]);
            printf("\n");
        } else if (strcmp(command, "ik") == 0) {
            int leg, status, k, branch_status[4], within[4];
            double p[3], joints[12], residual[4];
            if (scanf("%d %lf %lf %lf", &leg, &p[0], &p[1], &p[2]) != 4) return 1;
            status = CALL(_leg_ik)(leg, p, joints, residual, branch_status, within);
            printf("%d", status);
            for (k = 0; k < 12; ++k) printf(" %.17g", joints[k]);
            for (k = 0; k < 4; ++k) printf(" %.17g", residual[k]);
            for (k = 0; k < 4; ++k) printf(" %d", branch_status[k]);
            for (k = 0; k < 4; ++k) printf(" %d", within[k]);
            printf("\n");
        } else if (strcmp(command, "torques") == 0) {
            double q[3 * LEGS], f[3 * LEGS], tau[3 * LEGS];
            int k, status;
            for (k = 0; k < 3 * LEGS; ++k) if (scanf("%lf", &q[k]) != 1) return 1;
            for (k = 0; k < 3 * LEGS; ++k) if (scanf("%lf", &f[k]) != 1) return 1;
            status = CALL(_joint_torques)(q, f, tau);
            printf("%d", status);
            for (k = 0; k < 3 * LEGS; ++k) printf(" %.17g", tau[k]);
            printf("\n");
        } else {
            return 1;
        }
    }
    return 0;
}
