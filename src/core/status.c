/* Status codes to text, from the one list in include/stickslip/core/status.h. */
#include "stickslip/core/status.h"

const char *ss_status_message(int status)
{
    switch (status) {
#define SS_STATUS_TEXT(name, value, text) \
    case value:                           \
        return text;
        SS_STATUS_LIST(SS_STATUS_TEXT)
#undef SS_STATUS_TEXT
    default:
        return "unknown status";
    }
}

const char *ss_status_name(int status)
{
    switch (status) {
#define SS_STATUS_NAME(name, value, text) \
    case value:                           \
        return #name;
        SS_STATUS_LIST(SS_STATUS_NAME)
#undef SS_STATUS_NAME
    default:
        return "SS_UNKNOWN";
    }
}
