# module index
