# Introspection of a DDS domain from discovery alone (softloop-topic, softloop-record): statistics and reader QoS
# choice (pure), type descriptions and sample text over Fast DDS DynamicTypes, the observing participant.
softloop_add_library(introspect
  SOURCES stats.cpp reader_qos.cpp type_description.cpp sample_text.cpp cdr_check.cpp raw_type.cpp sample_decoder.cpp observer.cpp
  DEPS softloop::app softloop::proto softloop::security softloop::dds fastcdr fastrtps OpenSSL::Crypto)
