# Device emulators: handd-fake, the pty emulator of the serial gloves and trackers.
handd_subdirs()
