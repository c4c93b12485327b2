/*
 * Private: the library's one value of pi (C11 has no M_PI).
 */
#ifndef KIWI_SRC_BASE_CONSTANTS_H
#define KIWI_SRC_BASE_CONSTANTS_H

#define KIWI__PI 3.14159265358979323846

#endif /* KIWI_SRC_BASE_CONSTANTS_H */
