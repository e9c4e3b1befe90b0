# devices/: transports, drivers and emulators for the rigs' sensors (DESIGN section 6).
# Nothing here yet: the acquisition issue fills it. Packet decoding is in engine/sensors.
