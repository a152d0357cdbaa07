/* Test driver of fogcal_eval.c: opens the record (copied to an odd address),
 * runs its self-test, evaluates every input of vectors.csv and checks that every
 * single-bit flip of the record is refused. Output, one line each:
 *   open S / self_test S / flips R of N refused / then "rate status" per vector. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fogcal_eval.h"

static unsigned char storage[8192 + 1];

int main(int argc, char **argv)
{
    FILE *f;
    unsigned char *rec_bytes = storage + 1; /* deliberately misaligned */
    size_t len, bit, refused = 0;
    fogcal_record rec, probe;
    fogcal_status s;
    char line[512];
    if (argc != 3) {
        return 2;
    }
    f = fopen(argv[1], "rb");
    if (f == NULL) {
        return 2;
    }
    len = fread(rec_bytes, 1, 8192, f);
    fclose(f);
    s = fogcal_record_open(rec_bytes, len, &rec);
    printf("open %d\n", (int)s);
    if (s != FOGCAL_OK) {
        return 1;
    }
    printf("self_test %d\n", (int)fogcal_record_self_test(&rec));
    for (bit = 0; bit < 8 * len; ++bit) {
        rec_bytes[bit / 8] ^= (unsigned char)(1u << (bit % 8));
        if (fogcal_record_open(rec_bytes, len, &probe) == FOGCAL_BAD_RECORD) {
            ++refused;
        }
        rec_bytes[bit / 8] ^= (unsigned char)(1u << (bit % 8));
    }
    printf("flips %lu of %lu refused\n", (unsigned long)refused, (unsigned long)(8 * len));
    f = fopen(argv[2], "r");
    if (f == NULL || fgets(line, sizeof line, f) == NULL) {
        return 2;
    }
    while (fgets(line, sizeof line, f) != NULL) {
        char *end;
        float u = strtof(line, &end);
        float t = strtof(end + 1, NULL);
        float rate = 0.0f;
        s = fogcal_eval(&rec, u, t, &rate);
        printf("%.9g %d\n", (double)rate, (int)s);
    }
    fclose(f);
    return 0;
}
