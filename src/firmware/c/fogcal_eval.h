/* fogcal_eval.h: evaluates a fogcal calibration record (fogcal FOGCAL_VERSION_TEXT).
 *
 * C99, float only (no double), no malloc, reentrant: all state is in the caller's
 * fogcal_record, which points into the record's bytes (any alignment; they must
 * stay valid while it is used). Firmware built once serves every gyro: write each
 * unit's calibration.bin to its EEPROM or flash sector, then at boot
 *
 *     fogcal_record rec;
 *     if (fogcal_record_open(bytes, len, &rec) != FOGCAL_OK ||
 *         fogcal_record_self_test(&rec) != FOGCAL_OK) { ... refuse to run ... }
 *     status = fogcal_eval(&rec, u_v, t_c, &rate_dps);
 *
 * Feed t_c from the temperature the record names (fogcal_info.temperature_source:
 * FOGCAL_TEMP_GYRO, the gyro's own sensor; FOGCAL_TEMP_CHAMBER, the chamber's). */
#ifndef FOGCAL_EVAL_H
#define FOGCAL_EVAL_H

#include <stddef.h>
#include <stdint.h>

#include "fogcal_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The record schema version this evaluator reads. */
#define FOGCAL_RECORD_VERSION 1u

/* fogcal_info.temperature_source */
#define FOGCAL_TEMP_UNKNOWN 0u
#define FOGCAL_TEMP_GYRO 1u
#define FOGCAL_TEMP_CHAMBER 2u

/* fogcal_info.out_of_range */
#define FOGCAL_POLICY_CLAMP 0u
#define FOGCAL_POLICY_EXTRAPOLATE 1u
#define FOGCAL_POLICY_NAN 2u

/* An opened record: where its parts are, read on every evaluation. */
typedef struct fogcal_record {
    const unsigned char *bytes; /* the record, length len */
    size_t len;
    const unsigned char *trend;   /* scaling f32[4] then coefficients, or NULL */
    const unsigned char *neurons; /* N × (c_u, c_T, w) f32 */
    unsigned trend_kind;          /* 0 none, 1 Chebyshev, 2 physical (inverse of Eq. 1) */
    unsigned degree;              /* trend degree */
    unsigned neuron_count;
    unsigned policy; /* FOGCAL_POLICY_* */
    unsigned target; /* 0: rate = omega_c + y; 1: rate = y */
    float range[4];  /* u_lo, u_hi (V), t_lo, t_hi (degC) */
    float k0, u0, offset[2], half_range[2], b2, output_bias;
} fogcal_record;

/* Identity of an opened record. */
typedef struct fogcal_info {
    uint8_t model_id[8];           /* SHA-256 of the evaluator block, first 8 bytes */
    char serial[17];               /* gyro serial, NUL-terminated ("" when none) */
    uint32_t calibration_date;     /* Unix seconds, UTC (0 when unknown) */
    uint16_t fogcal_version[3];    /* major, minor, patch */
    uint8_t temperature_source;    /* FOGCAL_TEMP_* */
    uint8_t out_of_range;          /* FOGCAL_POLICY_* */
    float range[4];                /* in-range box: u_lo, u_hi (V), t_lo, t_hi (degC) */
    float verification_rms_dps;    /* NaN when not measured */
    float verification_max_dps;    /* NaN when not measured */
    float f32_bound_dps;           /* stated float32 bound, deg/s */
    uint16_t neurons;
    uint8_t trend_degree;
    uint8_t trend_kind;            /* 0 none, 1 Chebyshev, 2 physical */
    uint32_t record_bytes;
} fogcal_info;

/* Check magic, version, lengths, CRC-32 and every number of the record in
 * bytes[0, len); fill rec. FOGCAL_BAD_RECORD (rec unusable) or FOGCAL_OK. */
fogcal_status fogcal_record_open(const unsigned char *bytes, size_t len, fogcal_record *rec);

/* Compensated rate (deg/s) at output voltage u_v (V) and temperature t_c (degC)
 * under the record's out-of-range policy. A NaN/infinite input gives NaN and
 * FOGCAL_INVALID_INPUT. */
fogcal_status fogcal_eval(const fogcal_record *rec, float u_v, float t_c, float *rate_dps);

/* Evaluate the record's four check vectors: FOGCAL_OK when each status matches and
 * each rate is within the record's float32 bound, FOGCAL_BAD_RECORD otherwise. */
fogcal_status fogcal_record_self_test(const fogcal_record *rec);

/* The record's identity. */
fogcal_status fogcal_record_info(const fogcal_record *rec, fogcal_info *info);

#ifdef __cplusplus
}
#endif

#endif /* FOGCAL_EVAL_H */
