lucent_add_test(camera SOURCES CameraTest.cpp LIBS lucent::camera)
