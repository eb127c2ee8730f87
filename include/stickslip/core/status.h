/*
 * Status codes and error reports of the stickslip library. Every fallible
 * function returns an int status: 0 success, positive an informational stop
 * (the run ended for a reason the caller may want to know), negative an error.
 * The codes and their messages come from one list macro. On error a function
 * also fills the caller's ss_error (never a global): the offending key, when
 * there is one, and a one-line message naming the value and what is allowed.
 */
#ifndef STICKSLIP_STATUS_H
#define STICKSLIP_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

#define SS_STATUS_LIST(X)                                                    \
    X(SS_OK, 0, "success")                                                   \
    X(SS_STEADY_SLIDING, 1, "the bit slides steadily and never sticks again") \
    X(SS_STOPPED, 2, "stopped by the caller's callback")                     \
    X(SS_STEADY_STUCK, 3, "the bit stays stuck for ever")                    \
    X(SS_ERR_INPUT, -1, "invalid input")                                     \
    X(SS_ERR_EVENT_LIMIT, -2, "event limit reached")                         \
    X(SS_ERR_NOMEM, -3, "out of memory")                                     \
    X(SS_ERR_NUMERIC, -4, "numerical failure")                               \
    X(SS_ERR_IO, -5, "cannot read or write a file")

enum ss_status {
#define SS_STATUS_ENUM(name, value, text) name = value,
    SS_STATUS_LIST(SS_STATUS_ENUM)
#undef SS_STATUS_ENUM
};

/* Filled by a failing call; owned by the caller, no allocation. */
typedef struct ss_error {
    int status;        /* the status returned with it */
    char key[64];      /* the config key concerned, or "" */
    char message[320]; /* one line, no trailing newline */
} ss_error;

/* Static text for a status code ("unknown status" for others). */
const char *ss_status_message(int status);
/* The code's identifier, e.g. "SS_ERR_INPUT". */
const char *ss_status_name(int status);

#ifdef __cplusplus
}
#endif
#endif
