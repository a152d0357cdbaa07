//! Reading turntable and thermostat logs as they come off lab equipment.
