/* firmware.h - the two entry points the sketch calls. */
#ifndef ROBOBK_FIRMWARE_H
#define ROBOBK_FIRMWARE_H

void fw_setup(void);
void fw_loop(void);

#endif
