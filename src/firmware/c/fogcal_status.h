/* fogcal_status.h: the status every fogcal evaluation returns (fogcal FOGCAL_VERSION_TEXT).
 * Included by fogcal_eval.h and by every PREFIX_model.h, so all of them can be
 * included together. */
#ifndef FOGCAL_STATUS_H
#define FOGCAL_STATUS_H

typedef enum {
    FOGCAL_OK = 0,            /* in range: the model's rate */
    FOGCAL_CLAMPED = 1,       /* outside, policy clamp: the rate at the clamped input */
    FOGCAL_OUT_OF_RANGE = 2,  /* outside, policy extrapolate (the rate) or nan (NaN) */
    FOGCAL_INVALID_INPUT = 3, /* a NaN or infinite input: NaN */
    FOGCAL_BAD_RECORD = 4     /* the record failed its checks: nothing evaluated */
} fogcal_status;

#endif /* FOGCAL_STATUS_H */
