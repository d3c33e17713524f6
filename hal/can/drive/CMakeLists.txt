# bikesim_can_drive: the drive side of CANopen (the slave's object dictionary and SDO server, the CiA 402 device state
# machine), used by the rig emulator (tools/bikesim-rig) and the tests; bikesimd, the master, never links it.
bikesim_add_library(bikesim_can_drive SOURCES src/sdo_server.cpp src/cia402_device.cpp DEPS bikesim_can)
