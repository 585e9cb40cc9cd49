/* The bare cascade at one design (cascade.cpp), for the firmware's cost figures. C99. */
#ifndef HEAVEKIT_CASCADE_H
#define HEAVEKIT_CASCADE_H
#include "heavekit_runtime.h"
#ifdef __cplusplus
extern "C" {
#endif
/* 0 when the table has the family and the design is valid. */
int cascade_start(heavekit_family family, heavekit_real sample_rate_hz, heavekit_real omega_p_rad_s,
                  heavekit_real amplitude_m, heavekit_real sigma2_m2_s3);
heavekit_real cascade_step(heavekit_real u_m_s2); /* u = a_z - g */
#ifdef __cplusplus
}
#endif
#endif
