/* References every evaluator entry point, so that a linker keeps them all. */
#include "fogcal_eval.h"

float fogcal_size_probe(const unsigned char *bytes, size_t len, float u, float t);

float fogcal_size_probe(const unsigned char *bytes, size_t len, float u, float t)
{
    fogcal_record rec;
    fogcal_info info;
    float rate = 0.0f;
    if (fogcal_record_open(bytes, len, &rec) != FOGCAL_OK ||
        fogcal_record_self_test(&rec) != FOGCAL_OK ||
        fogcal_record_info(&rec, &info) != FOGCAL_OK) {
        return 0.0f;
    }
    (void)fogcal_eval(&rec, u, t, &rate);
    return rate;
}
