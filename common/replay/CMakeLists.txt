# Replay of recordings (softloop-replay): the recorded commands and the byte-for-byte state check, no DDS.
softloop_add_library(replay SOURCES replay.cpp DEPS softloop::record softloop::dds)
