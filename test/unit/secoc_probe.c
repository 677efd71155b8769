/* SPDX-License-Identifier: Apache-2.0 */
/* AES-128-CMAC with lcp-ecu's mbedTLS code (firmware_sim/secoc.c), for the differential
 * test against the Python signer (test/py/test_secoc.py). stdin lines: '<32 hex key>
 * <hex message>' (an empty message is '-'); stdout: the 16-byte CMAC in hex, or 'error'. */
#include <stdio.h>
#include <string.h>

#include "secoc.h"

static int unhex(const char *s, uint8_t *out, size_t max, size_t *n)
{
    size_t len = strlen(s);
    if (strcmp(s, "-") == 0) {
        *n = 0;
        return 0;
    }
    if (len % 2u != 0u || len / 2u > max) {
        return -1;
    }
    for (size_t i = 0; i < len / 2u; ++i) {
        unsigned b;
        if (sscanf(s + 2u * i, "%2x", &b) != 1) {
            return -1;
        }
        out[i] = (uint8_t)b;
    }
    *n = len / 2u;
    return 0;
}

int main(void)
{
    static char line[8192];
    static char khex[64], mhex[8192];
    static uint8_t msg[4096];
    while (fgets(line, sizeof line, stdin) != NULL) {
        uint8_t key[16], mac[16];
        size_t kn = 0, mn = 0;
        lcp_secoc_t s;
        if (sscanf(line, "%63s %8191s", khex, mhex) != 2 || unhex(khex, key, 16, &kn) != 0 || kn != 16u ||
            unhex(mhex, msg, sizeof msg, &mn) != 0 || lcp_secoc_init(&s, key, 0) != 0) {
            printf("error\n");
            fflush(stdout);
            continue;
        }
        int r = lcp_secoc_cmac(&s, msg, mn, mac);
        lcp_secoc_free(&s);
        if (r != 0) {
            printf("error\n");
        } else {
            for (unsigned i = 0; i < 16u; ++i) {
                printf("%02x", mac[i]);
            }
            printf("\n");
        }
        fflush(stdout);
    }
    return 0;
}
