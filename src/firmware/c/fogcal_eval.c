/* fogcal_eval.c: evaluates a fogcal calibration record (fogcal FOGCAL_VERSION_TEXT).
 * C99, float only, no malloc, no libm beyond expf and asinf (the physical trend); see fogcal_eval.h and the README's
 * record layout. The operations and their order are those of fogcal's Rust
 * evaluator (src/firmware/eval.rs), so both give the same float results. */
#include "fogcal_eval.h"

#include <math.h>
#include <string.h>

#define HEADER_LEN 64u
#define OFF_LENGTH 8u
#define OFF_SERIAL 20u
#define OFF_DATE 36u
#define OFF_VERSION 40u
#define OFF_TEMP 46u
#define OFF_VER_RMS 48u
#define OFF_VER_MAX 52u
#define OFF_BOUND 56u
#define OFF_VECTORS 60u
#define OFF_POLICY 64u
#define OFF_TARGET 65u
#define OFF_KIND 66u
#define OFF_DEGREE 67u
#define OFF_NEURONS 68u
#define OFF_RANGE 72u
#define OFF_K0 88u
#define OFF_TREND 120u
#define MAX_DEGREE 12u
#define MAX_PHYSICAL_DEGREE 4u
#define MAX_NEURONS 4096u
#define VECTORS 4u

static uint32_t rd_u16(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8);
}

static uint32_t rd_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

/* A little-endian binary32 at any alignment. */
static float rd_f32(const unsigned char *p)
{
    uint32_t bits = rd_u32(p);
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* True for a finite float: x − x is 0 except for NaN and infinities. */
static int finite_f(float x)
{
    float d = x - x;
    return d == 0.0f;
}

/* CRC-32/ISO-HDLC (zlib's), bitwise. */
static uint32_t crc32_iso_hdlc(const unsigned char *p, size_t n)
{
    uint32_t crc = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; ++i) {
        crc ^= p[i];
        for (k = 0; k < 8; ++k) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return ~crc;
}

fogcal_status fogcal_record_open(const unsigned char *bytes, size_t len, fogcal_record *rec)
{
    size_t trend_len, vectors_at, i, n_floats;
    unsigned kind, degree, neurons;
    const unsigned char *p;
    if (bytes == NULL || rec == NULL || len < HEADER_LEN + 56u + VECTORS * 16u + 4u) {
        return FOGCAL_BAD_RECORD;
    }
    if (bytes[0] != 'F' || bytes[1] != 'O' || bytes[2] != 'G' || bytes[3] != 'C' ||
        rd_u16(bytes + 4) != FOGCAL_RECORD_VERSION || rd_u16(bytes + 6) != HEADER_LEN ||
        rd_u32(bytes + OFF_LENGTH) != len ||
        rd_u32(bytes + len - 4u) != crc32_iso_hdlc(bytes, len - 4u)) {
        return FOGCAL_BAD_RECORD;
    }
    kind = bytes[OFF_KIND];
    degree = bytes[OFF_DEGREE];
    neurons = (unsigned)rd_u16(bytes + OFF_NEURONS);
    if (kind > 2u || degree > (kind == 0u ? 0u : (kind == 1u ? MAX_DEGREE : MAX_PHYSICAL_DEGREE)) ||
        neurons > MAX_NEURONS || bytes[OFF_POLICY] > 2u || bytes[OFF_TARGET] > 1u ||
        bytes[OFF_TEMP] > 2u || bytes[47] != 0u || rd_u16(bytes + 70) != 0u) {
        return FOGCAL_BAD_RECORD;
    }
    trend_len = kind == 1u   ? 4u * (4u + (degree + 1u) * (degree + 2u) / 2u)
                : kind == 2u ? 4u * (4u + 3u * (degree + 1u))
                             : 0u;
    vectors_at = OFF_TREND + trend_len + 12u * neurons;
    if (vectors_at + VECTORS * 16u + 4u != len || rd_u32(bytes + OFF_VECTORS) != vectors_at) {
        return FOGCAL_BAD_RECORD;
    }
    /* Every number of the evaluator block finite. */
    n_floats = (vectors_at - OFF_RANGE) / 4u;
    for (i = 0; i < n_floats; ++i) {
        if (!finite_f(rd_f32(bytes + OFF_RANGE + 4u * i))) {
            return FOGCAL_BAD_RECORD;
        }
    }
    if (!finite_f(rd_f32(bytes + OFF_BOUND)) || rd_f32(bytes + OFF_BOUND) < 0.0f) {
        return FOGCAL_BAD_RECORD;
    }
    rec->bytes = bytes;
    rec->len = len;
    rec->trend_kind = kind;
    rec->degree = degree;
    rec->neuron_count = neurons;
    rec->policy = bytes[OFF_POLICY];
    rec->target = bytes[OFF_TARGET];
    rec->trend = kind ? bytes + OFF_TREND : NULL;
    rec->neurons = bytes + OFF_TREND + trend_len;
    for (i = 0; i < 4u; ++i) {
        rec->range[i] = rd_f32(bytes + OFF_RANGE + 4u * i);
    }
    p = bytes + OFF_K0;
    rec->k0 = rd_f32(p);
    rec->u0 = rd_f32(p + 4);
    rec->offset[0] = rd_f32(p + 8);
    rec->offset[1] = rd_f32(p + 12);
    rec->half_range[0] = rd_f32(p + 16);
    rec->half_range[1] = rd_f32(p + 20);
    rec->b2 = rd_f32(p + 24);
    rec->output_bias = rd_f32(p + 28);
    if (rec->range[0] > rec->range[1] || rec->range[2] > rec->range[3] || rec->k0 == 0.0f ||
        !(rec->half_range[0] > 0.0f) || !(rec->half_range[1] > 0.0f) || rec->b2 < 0.0f ||
        (kind != 0u && rd_f32(bytes + OFF_TREND + 4) < 0.0f) ||
        (kind == 1u && rd_f32(bytes + OFF_TREND + 12) < 0.0f)) {
        return FOGCAL_BAD_RECORD;
    }
    return FOGCAL_OK;
}

/* (2x − sum)/width, 0 for a constant input. */
static float scale(float x, const unsigned char *p)
{
    float sum = rd_f32(p), width = rd_f32(p + 4);
    return width > 0.0f ? (2.0f * x - sum) / width : 0.0f;
}

/* Clenshaw's sum of the n-term Chebyshev series at c (f32 in the record) at x. */
static float clenshaw(const unsigned char *c, unsigned n, float x)
{
    float x2 = x + x, b1 = 0.0f, b2 = 0.0f, b0;
    unsigned k;
    for (k = n - 1u; k >= 1u; --k) {
        b0 = x2 * b1 + rd_f32(c + 4u * k) - b2;
        b2 = b1;
        b1 = b0;
    }
    return x * b1 + rd_f32(c) - b2;
}

/* The physical trend asin(z)/kg(T) - (u - u0_nom)/K0_nom, z = (u - u0(T))/kd(T), with
 * z taken at +-1 off the sensor curve; *on_curve is 0 there (and for a NaN z). */
static float physical(const fogcal_record *r, float u_v, float t_c, int *on_curve)
{
    const unsigned char *p = r->trend;
    unsigned n = r->degree + 1u;
    float xt = scale(t_c, p);
    float k0 = rd_f32(p + 8), u0_nom = rd_f32(p + 12);
    float u0 = clenshaw(p + 16, n, xt);
    float kd = clenshaw(p + 16 + 4u * n, n, xt);
    float kg = clenshaw(p + 16 + 8u * n, n, xt);
    float z = (u_v - u0) / kd, rate;
    *on_curve = z >= -1.0f && z <= 1.0f;
    z = z < -1.0f ? -1.0f : (z > 1.0f ? 1.0f : z);
    rate = asinf(z) / kg;
    return k0 != 0.0f ? rate - (u_v - u0_nom) / k0 : rate;
}

static float polynomial(const fogcal_record *r, float u_v, float t_c)
{
    float along_t[MAX_DEGREE + 1u];
    const unsigned char *c = r->trend + 16;
    float xu = scale(u_v, r->trend), xt = scale(t_c, r->trend + 8);
    unsigned j, d = r->degree;
    for (j = 0; j <= d; ++j) {
        along_t[j] = clenshaw(c, d - j + 1u, xu);
        c += 4u * (d - j + 1u);
    }
    /* along_t as a series: the same recurrence on an array in memory. */
    {
        float x2 = xt + xt, b1 = 0.0f, b2 = 0.0f, b0;
        unsigned k;
        for (k = d; k >= 1u; --k) {
            b0 = x2 * b1 + along_t[k] - b2;
            b2 = b1;
            b1 = b0;
        }
        return xt * b1 + along_t[0] - b2;
    }
}

/* The rate with no range check; *on_curve is 0 off the physical trend's curve. */
static float rate_unchecked(const fogcal_record *r, float u_v, float t_c, int *on_curve)
{
    float x0 = (u_v - r->offset[0]) / r->half_range[0];
    float x1 = (t_c - r->offset[1]) / r->half_range[1];
    float acc = 0.0f, network, y;
    const unsigned char *n = r->neurons;
    unsigned j;
    for (j = 0; j < r->neuron_count; ++j, n += 12) {
        float d0 = x0 - rd_f32(n), d1 = x1 - rd_f32(n + 4);
        float r2 = d0 * d0 + d1 * d1;
        acc = rd_f32(n + 8) * expf(-(r->b2 * r2)) + acc;
    }
    network = acc + r->output_bias;
    *on_curve = 1;
    y = r->trend_kind == 1u   ? polynomial(r, u_v, t_c) + network
        : r->trend_kind == 2u ? physical(r, u_v, t_c, on_curve) + network
                              : network;
    return r->target == 0u ? (u_v - r->u0) / r->k0 + y : y;
}

fogcal_status fogcal_eval(const fogcal_record *rec, float u_v, float t_c, float *rate_dps)
{
    const float *g;
    float u, t;
    int on_curve;
    if (rec == NULL || rate_dps == NULL) {
        return FOGCAL_BAD_RECORD;
    }
    if (!finite_f(u_v) || !finite_f(t_c)) {
        *rate_dps = NAN;
        return FOGCAL_INVALID_INPUT;
    }
    g = rec->range;
    if (g[0] <= u_v && u_v <= g[1] && g[2] <= t_c && t_c <= g[3]) {
        *rate_dps = rate_unchecked(rec, u_v, t_c, &on_curve);
        if (on_curve) {
            return FOGCAL_OK;
        }
        /* Inside the box but off the sensor curve: out of range, as outside the box
         * (the value is the arcsine's at z = +-1). */
        switch (rec->policy) {
        case FOGCAL_POLICY_CLAMP:
            return FOGCAL_CLAMPED;
        case FOGCAL_POLICY_EXTRAPOLATE:
            return FOGCAL_OUT_OF_RANGE;
        default:
            *rate_dps = NAN;
            return FOGCAL_OUT_OF_RANGE;
        }
    }
    switch (rec->policy) {
    case FOGCAL_POLICY_CLAMP:
        u = u_v < g[0] ? g[0] : (u_v > g[1] ? g[1] : u_v);
        t = t_c < g[2] ? g[2] : (t_c > g[3] ? g[3] : t_c);
        *rate_dps = rate_unchecked(rec, u, t, &on_curve);
        return FOGCAL_CLAMPED;
    case FOGCAL_POLICY_EXTRAPOLATE:
        *rate_dps = rate_unchecked(rec, u_v, t_c, &on_curve);
        return FOGCAL_OUT_OF_RANGE;
    default:
        *rate_dps = NAN;
        return FOGCAL_OUT_OF_RANGE;
    }
}

fogcal_status fogcal_record_self_test(const fogcal_record *rec)
{
    const unsigned char *v;
    float bound, rate, expected, diff;
    unsigned k;
    if (rec == NULL || rec->bytes == NULL) {
        return FOGCAL_BAD_RECORD;
    }
    bound = rd_f32(rec->bytes + OFF_BOUND);
    v = rec->bytes + rd_u32(rec->bytes + OFF_VECTORS);
    for (k = 0; k < VECTORS; ++k, v += 16) {
        fogcal_status s = fogcal_eval(rec, rd_f32(v), rd_f32(v + 4), &rate);
        expected = rd_f32(v + 8);
        diff = rate - expected;
        if ((uint32_t)s != rd_u32(v + 12) ||
            (finite_f(expected) && !(diff <= bound && -diff <= bound))) {
            return FOGCAL_BAD_RECORD;
        }
    }
    return FOGCAL_OK;
}

fogcal_status fogcal_record_info(const fogcal_record *rec, fogcal_info *info)
{
    const unsigned char *b;
    unsigned k;
    if (rec == NULL || rec->bytes == NULL || info == NULL) {
        return FOGCAL_BAD_RECORD;
    }
    b = rec->bytes;
    memcpy(info->model_id, b + 12, 8);
    memcpy(info->serial, b + OFF_SERIAL, 16);
    info->serial[16] = '\0';
    info->calibration_date = rd_u32(b + OFF_DATE);
    for (k = 0; k < 3u; ++k) {
        info->fogcal_version[k] = (uint16_t)rd_u16(b + OFF_VERSION + 2u * k);
    }
    info->temperature_source = b[OFF_TEMP];
    info->out_of_range = b[OFF_POLICY];
    for (k = 0; k < 4u; ++k) {
        info->range[k] = rec->range[k];
    }
    info->verification_rms_dps = rd_f32(b + OFF_VER_RMS);
    info->verification_max_dps = rd_f32(b + OFF_VER_MAX);
    info->f32_bound_dps = rd_f32(b + OFF_BOUND);
    info->neurons = (uint16_t)rec->neuron_count;
    info->trend_degree = (uint8_t)rec->degree;
    info->trend_kind = (uint8_t)rec->trend_kind;
    info->record_bytes = (uint32_t)rec->len;
    return FOGCAL_OK;
}
