# module io
