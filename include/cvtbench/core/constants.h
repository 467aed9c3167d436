/*
 * Mathematical constants, defined once for every layer (C11 has no M_PI).
 */
#ifndef CVTBENCH_CONSTANTS_H
#define CVTBENCH_CONSTANTS_H

#define CVT_PI 3.14159265358979323846

#endif
