# module camera
