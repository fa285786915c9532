/* command.h - the command dispatch table. */
#ifndef ROBOBK_COMMAND_H
#define ROBOBK_COMMAND_H

#include <stdint.h>

/* Run command `cmd` with n argument bytes; reply fields go to out (*out_len bytes).
 * Returns 0 (ACK) or an RBK_ERR_* code (NAK). */
uint8_t command_dispatch(uint8_t cmd, const uint8_t *args, uint8_t n, uint8_t *out,
                         uint8_t *out_len);

#endif
