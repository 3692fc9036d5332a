lucent_add_test(camera SOURCES CameraTest.cpp OrbitControllerTest.cpp LIBS lucent::camera)
