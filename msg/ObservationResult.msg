Header header
string object_id
uint8 IDENTIFIED=0
uint8 REJECTED=1
uint8 FAILED=2
uint8 result
