/* SPDX-License-Identifier: Apache-2.0 */
/**
 * @file config_file.h
 * @brief Planner config file: planner defaults overridden by `key = value` lines.
 *
 * Format: one `key = value` per line; `#` starts a comment; blank lines ignored. Keys
 * are the field names of lcp_config_t (lib/include/lcp/lcp_config.h) and the ECU's own
 * `gate_steer_rate_max_radps`; values are decimal numbers, except the paths of
 * `secoc.key_file` and `secoc.state_file` (see lcp_ecu_file_opts_t). An unknown key, a value that
 * is not a number, or a config that lcp_config_validate() rejects is an error that
 * names the file, the line and the key.
 *
 * The classifier W (eq. 10; rows named by lcp_pattern_row_name(), behaviours lc, wait,
 * acc, dec) has two text forms:
 *  - factored, W[b][r][c] = row[r][b] * column[c]: `weights.<row> = lc wait acc dec`
 *    (4 numbers) and `weights.columns = c0 .. c13` (LCP_PATTERN_COLS numbers); rows and
 *    columns not given keep their defaults (lcp_config_weight_factors_default()); when
 *    any factored key appears, W is rebuilt from the factors;
 *  - full, `weights.<row>.<behaviour> = c0 .. c13`: one row of W, applied after the
 *    factored form (lcp_config_print() writes this form).
 * A wrong count or a non-finite number is a one-line error naming the key.
 */
#ifndef LCP_CONFIG_FILE_H
#define LCP_CONFIG_FILE_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "lcp/lcp.h"

/** Longest path a `secoc.*` key takes. */
#define LCP_CONFIG_PATH_MAX 512u

/** ECU options that live in the same file. */
typedef struct {
    double gate_steer_rate_max_radps;
    uint8_t tick_s_set;        /**< the file set tick_s (it then sets the period, see lcp-ecu) */
    /** `secoc.key_file = PATH`: authentication required with this key (docs/secoc.md);
     *  `secoc.state_file = PATH`: where lcp-ecu keeps the last trip it accepted. A
     *  relative path is taken from the config file's folder; "" = not set. */
    char secoc_key_file[LCP_CONFIG_PATH_MAX];
    char secoc_state_file[LCP_CONFIG_PATH_MAX];
} lcp_ecu_file_opts_t;

/**
 * Apply `text` (the file contents) to cfg/opts. name is used in messages.
 * @return 0 on success, else -1 with a one-line message in msg.
 */
int lcp_config_parse(const char *name, const char *text, lcp_config_t *cfg, lcp_ecu_file_opts_t *opts, char *msg,
                     size_t msg_len);

/** Write every key as a `key = value` line (a file lcp_config_parse() reads back to the
 *  same values). @return 0, or -1 on a write error. */
int lcp_config_print(FILE *out, const lcp_config_t *cfg, const lcp_ecu_file_opts_t *opts);

/** Read the file at path and lcp_config_parse() it. */
int lcp_config_load(const char *path, lcp_config_t *cfg, lcp_ecu_file_opts_t *opts, char *msg, size_t msg_len);

#endif
